#!/usr/bin/env python3
"""Speed of chutepost on paper-scene dumps (make bench-post), in one run on one machine.

1. Generates (or reuses) at least --gigabytes of dumps of the paper scene: a 24 degree
   run from the scene's settled bed, text atom dumps (17 digits), contact dumps and
   binary atom dumps of the same frames.
2. Times `chutepost profiles` end to end (profiles computed and written) on the text
   atoms + contacts, on the binary atoms + contacts, on the binary atoms alone; the
   maximum resident memory of each; and the same on half of the frames (memory must
   not grow with the number of frames).
3. Times `wc -l` on the same text files (the physical reference) and numpy's
   `loadtxt` on a slice (the common alternative).
Writes docs/measured/postproc-throughput.md.
"""
import argparse
import glob
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

from vibrochute.files import write_atomic
from vibrochute.layout import ROOT

STAGE = os.path.join(ROOT, "workflow", "stage.py")


def total_bytes(files):
    return sum(os.path.getsize(f) for f in files)


FRAME_EVERY = 50  # steps between frames


def run_frames(stage_dir, bed, frames, fmt, mpirun, every=FRAME_EVERY, contacts=1):
    """A 24 degree paper-scene flow from the bed, dumping `frames` frames."""
    if os.path.exists(os.path.join(stage_dir, "done")):
        return
    ext = "txt" if fmt == "text" else "bin"
    subprocess.run([sys.executable, STAGE, "flow", "--dir", stage_dir, "--upstream", bed,
                    "--scene", "paper", "--mpirun", mpirun, "--var", "theta=24",
                    "--var", f"flow_time={frames * every * 1e-4:.6f}",
                    "--var", f"nv_sample_time={(frames - 1) * every * 1e-4:.6f}",
                    "--var", f"nv_dump_every={every}", "--var", f"atom_format={fmt}",
                    "--var", f"contact_dumps={contacts}",
                    "--var", f"atom_ext={ext}", "--var", "restart_every=0",
                    "--stamp", os.path.join(stage_dir, "done")], check=True)


def generate(runs, target_bytes, mpirun):
    """Text and binary dumps of the same frames; the frame count from a 10-frame probe."""
    bed = os.path.join(runs, "paper-particles", "bed")
    if not os.path.exists(os.path.join(bed, "final.restart")):
        sys.exit(f"bench_post: no settled paper bed in {bed}: run `make bed SCENE=paper RUNS={runs}`")
    out = os.path.join(runs, "bench-post")
    count_file = os.path.join(out, "frames")
    if not os.path.exists(count_file):
        probe = os.path.join(out, "probe")
        run_frames(probe, bed, 10, "text", mpirun)
        per_frame = total_bytes(glob.glob(os.path.join(probe, "dumps", "*"))) / 10
        with open(count_file, "w") as fh:
            fh.write(str(int(target_bytes / per_frame) + 1))
        shutil.rmtree(probe)
    frames = int(open(count_file).read())
    dirs = {fmt: os.path.join(out, fmt) for fmt in ("text", "bin")}
    for fmt, d in dirs.items():
        run_frames(d, bed, frames, fmt, mpirun)
    # binary atoms alone are 8x smaller: a longer series of them for the binary rate
    dirs["bin-large"] = os.path.join(out, "bin-large")
    per_frame = os.path.getsize(glob.glob(os.path.join(dirs["bin"], "dumps", "atoms.*"))[0])
    run_frames(dirs["bin-large"], bed, int(target_bytes / per_frame) + 1, "bin", mpirun, every=10, contacts=0)
    return dirs


def peak_rss(cmd):
    res = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, check=True, capture_output=True, text=True)
    return int(res.stderr.strip().splitlines()[-1]) / 1024


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", default="runs")
    p.add_argument("--gigabytes", type=float, default=1.05)
    p.add_argument("--chutepost", default=os.path.join(ROOT, "build", "postproc", "chutepost"))
    p.add_argument("--mpirun", default="mpirun -np 2")
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "measured", "postproc-throughput.md"))
    a = p.parse_args()
    dirs = generate(a.runs, a.gigabytes * 1e9, a.mpirun)
    text_atoms = sorted(glob.glob(os.path.join(dirs["text"], "dumps", "atoms.*")))
    contacts = sorted(glob.glob(os.path.join(dirs["text"], "dumps", "contacts.*")))
    bin_atoms = sorted(glob.glob(os.path.join(dirs["bin"], "dumps", "atoms.*")))
    meta = os.path.join(dirs["text"], "meta.json")
    tmp = tempfile.mkdtemp(prefix="vc-benchpost-")
    rows = []

    def bench(label, atoms, extra, files):
        cmd = [a.chutepost, "profiles", "--meta", meta, "-o", os.path.join(tmp, "p.csv"), *atoms, *extra]
        t0 = time.perf_counter()
        rss = peak_rss(cmd)
        wall = time.perf_counter() - t0
        nbytes = total_bytes(files)
        rows.append((label, len(atoms), nbytes, wall, rss))
        print(f"{label}: {nbytes / wall / 1e6:.0f} MB/s, {len(atoms) / wall:.1f} frames/s, {rss:.0f} MB", file=sys.stderr)

    half = len(text_atoms) // 2
    bench("text atoms + contacts", text_atoms, ["--contacts", ",".join(contacts)], text_atoms + contacts)
    bench("text atoms + contacts, half the frames", text_atoms[:half], ["--contacts", ",".join(contacts[:half])],
          text_atoms[:half] + contacts[:half])
    bench("text atoms only", text_atoms, ["--no-contacts"], text_atoms)
    bench("binary atoms + text contacts", bin_atoms, ["--contacts", ",".join(contacts)], bin_atoms + contacts)
    large = sorted(glob.glob(os.path.join(dirs["bin-large"], "dumps", "atoms.*")))
    bench("binary atoms only (the frames above)", bin_atoms, [], bin_atoms)
    bench("binary atoms only, long series", large, [], large)
    bench("binary atoms only, long series, half the frames", large[:len(large) // 2], [], large[:len(large) // 2])

    # physical reference: wc -l over the same text files
    t0 = time.perf_counter()
    subprocess.run(["wc", "-l", *text_atoms, *contacts], check=True, stdout=subprocess.DEVNULL)
    wc = time.perf_counter() - t0
    wc_bytes = total_bytes(text_atoms + contacts)
    # numpy loadtxt on a slice of the atom dumps
    numpy_rate = None
    chunk = text_atoms[:20]
    code = ("import sys, time, numpy as np\nt0 = time.perf_counter()\n"
            "for f in sys.argv[1:]: np.loadtxt(f, skiprows=9)\nprint(time.perf_counter() - t0)")
    for py in ("/usr/bin/python3", sys.executable):
        res = subprocess.run([py, "-c", code, *chunk], capture_output=True, text=True)
        if res.returncode == 0:
            numpy_rate = total_bytes(chunk) / float(res.stdout.strip())
            break
    shutil.rmtree(tmp, ignore_errors=True)

    load = os.getloadavg()[0]
    lines = ["# chutepost throughput (generated by workflow/bench_post.py)", "",
             f"Command: `make bench-post` (`python3 workflow/bench_post.py --runs {a.runs}`). Machine: "
             f"{platform.node()}, {os.cpu_count()} cores, {time.strftime('%Y-%m-%d')}. Dumps: the paper "
             f"scene (10.5k atoms) just tilted to 24 degrees (from the settled bed, a frame every 50 steps), {len(text_atoms)} frames; text atoms at 17 "
             "digits, contacts as the decks write them, binary atoms of the same frames. End to end: "
             "`chutepost profiles` reading, computing and writing the profiles; page cache warm "
             "(files read once before). Load average at the end of the run: "
             f"{load:.1f} (a value near 1 or more means another process shared the 2 cores).", "",
             "| input | frames | MB | s | MB/s | frames/s | peak memory (MB) |", "|---|---|---|---|---|---|---|"]
    for label, n, nbytes, wall, rss in rows:
        lines.append(f"| {label} | {n} | {nbytes / 1e6:.0f} | {wall:.2f} | {nbytes / wall / 1e6:.0f} | "
                     f"{n / wall:.1f} | {rss:.0f} |")
    lines += ["", f"Reference on the same text files: `wc -l` {wc_bytes / wc / 1e6:.0f} MB/s."]
    if numpy_rate:
        lines.append(f"numpy `loadtxt` on 20 text atom frames: {numpy_rate / 1e6:.0f} MB/s.")
    write_atomic(a.out, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
