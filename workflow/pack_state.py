#!/usr/bin/env python3
"""Pack what a stage needs to resume on another machine (or after its scratch space is
wiped) into one compressed tar: its meta.json, logs and newest restart, and of every
stage upstream the stamp and meta.json (and the direct upstream's final.restart, which
stage.py checks). Paths are relative to RUNS, modification times kept, so that

    tar -xJf STATE.tar.xz -C RUNS      # then the same make command as before

resumes the stage (make sees the upstream stages finished) from the packed restart.

    python3 workflow/pack_state.py RUNS/paper-particles/theta24/flow --runs RUNS -o STATE.tar.xz

A resumed stage rewrites the frames from its restart on, and only those. So when the
stage has dumped frames before its newest restart (a flow inside its NV sample window,
a vibrated case), the state packed is the newest restart at or before its first frame
(stage.py keeps that one while running), and the steps after it are run again; with
--with-dumps the newest restart is packed with the frames before it instead (large:
atoms and contacts of every frame). A vibrated case run with CYCLES=auto is the
exception: its steadiness is judged on chutepost steady's per-frame series
(bulk_series.csv), which is brought up to date from the dumps and packed with the
newest restart; the resumed case samples its SAMPLE_TIME from the frames it dumps
itself (workflow/auto_cycles.py counts only what is dumped). The stage's own
post-processed files are not packed (make rebuilds them); those of an upstream stage
that dumped (the NV control's profiles, balance and flow curves, which the case's make
target needs) are, with the marker make prune-dumps leaves (dumps/PRUNED.txt), as its
dumps stay behind.
"""
import argparse
import glob
import io
import os
import subprocess
import sys
import tarfile
import tempfile
import time

from vibrochute.files import atomic_path, load_json
from vibrochute.layout import ROOT
from vibrochute.stagedir import BULK_SERIES, dump_frames, own_restarts, window_start


SETTLE_SECONDS = 10


def upstream_of(stage_dir):
    """The previous stage's directory: by the layout of workflow/mk/config.mk (thetaT/flow
    <- bed <- base, case/vibrate <- thetaT/flow, or <- the neighbouring case's vibrate
    when it started from one: VIB_FROM, vib_from in its params), which holds in a moved
    tree too; else the one meta.json recorded (a stage run by hand elsewhere)."""
    meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    stage = meta.get("stage") or os.path.basename(stage_dir)
    parent = os.path.dirname(stage_dir)
    case_parent = os.path.dirname(parent)
    vib_from = meta.get("params", {}).get("vib_from", "nv")
    if stage == "vibrate" and vib_from != "nv":
        # the neighbour's folder: this case's name with the neighbour's frequency
        rest = os.path.basename(parent).split("-", 1)[1]
        vib_upstream = os.path.join(case_parent, f"f{vib_from}-{rest}", "vibrate")
    else:
        vib_upstream = os.path.join(case_parent, "flow")
    layout = {"vibrate": vib_upstream,
              "flow": os.path.join(os.path.dirname(parent), "bed"),
              "bed": os.path.join(parent, "base")}.get(stage)
    if layout and os.path.exists(os.path.join(layout, "meta.json")):
        return layout
    recorded = meta.get("upstream")
    return recorded if recorded and os.path.isdir(recorded) else None


def refresh_bulk_series(stage_dir, chutepost):
    """Bring a CYCLES=auto case's per-frame series up to date with its dumps (chutepost
    steady, its verdict written to a scratch folder: the run's own steady.json is left as
    the run wrote it); the steps it holds."""
    series = os.path.join(stage_dir, BULK_SERIES)
    with tempfile.TemporaryDirectory(prefix="pack-steady-") as tmp:
        res = subprocess.run([chutepost, "steady", "--run", stage_dir, "--bulk-series", series,
                              "-o", os.path.join(tmp, "steady.csv")], capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"pack_state: {series}: could not be brought up to date by "
                         f"{chutepost} steady:\n{res.stderr}")
    with open(series) as fh:
        return {int(line.split(",", 1)[0]) for line in fh.read().splitlines()[2:]}


def restart_and_frames(stage_dir, with_dumps, chutepost=None):
    """The restart to pack and the dump frames to pack with it (see the module doc)."""
    restarts = own_restarts(stage_dir)
    if not restarts:
        return None, []
    # a running stage may be writing its newest restart right now: skip one touched lately
    settled = [(s, r) for s, r in restarts if time.time() - os.path.getmtime(r) > SETTLE_SECONDS]
    settled = settled or restarts
    frames = dump_frames(stage_dir)
    step, path = settled[-1]
    before = sorted(f for f in frames if f < step)
    # a CYCLES=auto case between or inside its chunks (its stamp, done.cauto, not yet
    # written: a chunk that finished leaves the stage's status done)
    auto_running = (os.path.exists(os.path.join(stage_dir, BULK_SERIES))
                    and not glob.glob(os.path.join(stage_dir, "done*")))
    if auto_running and before and not with_dumps:
        missing = sorted(set(before) - refresh_bulk_series(stage_dir, chutepost))
        if missing:
            raise SystemExit(f"pack_state: {stage_dir}/{BULK_SERIES}: the frame of step "
                             f"{missing[0]} is not in it after chutepost steady read the dumps "
                             "(unreadable?); pass --with-dumps to pack the frames themselves")
        print(f"pack_state: packing the newest restart (step {step}) and {BULK_SERIES}, the "
              f"bulk series of its {len(before)} frames dumped before it (a CYCLES=auto case: "
              "judged steady on its whole history, sampled from the frames it dumps after "
              "the resume)", file=sys.stderr)
        return path, [os.path.join(stage_dir, BULK_SERIES)]
    finished = (load_json(os.path.join(stage_dir, "meta.json")) or {}).get("status") == "done"
    if finished and before and not with_dumps:
        print(f"pack_state: {stage_dir} is finished: packing its final state without its "
              f"{len(before)} dumped frames (results, not state; --with-dumps packs them)",
              file=sys.stderr)
    if with_dumps or finished or not before:
        return path, [p for f in before for p in frames[f]] if with_dumps else []
    start = window_start([s for s, _ in settled], min(frames))
    if start is None:
        raise SystemExit(
            f"pack_state: {stage_dir}: frames from step {before[0]} on are dumped before the "
            f"newest restart (step {step}) and no restart at or before step {before[0]} is "
            "left, so a resume from the packed state would miss them; pass --with-dumps to "
            f"pack them ({len(before)} frames)")
    print(f"pack_state: packing the restart of step {start}, not the newest ({step}): frames "
          f"from step {min(frames)} on would be lost otherwise (a resume runs steps "
          f"{start}-{step} again; --with-dumps packs the newest with its frames)", file=sys.stderr)
    return dict(settled)[start], []


def files_to_pack(stage_dir, with_dumps=False, chutepost=None):
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if meta is None:
        raise SystemExit(f"pack_state: {stage_dir}/meta.json: expected a stage directory "
                         "(written when a stage starts), found none")
    files = [os.path.join(stage_dir, "meta.json")]
    files += glob.glob(os.path.join(stage_dir, "log.lammps*"))
    files += glob.glob(os.path.join(stage_dir, "energy.txt*"))
    files += [os.path.join(stage_dir, n) for n in ("done",) if os.path.exists(os.path.join(stage_dir, n))]
    files += glob.glob(os.path.join(stage_dir, "done.*"))
    restart, frames = restart_and_frames(stage_dir, with_dumps, chutepost)
    files += ([restart] if restart else []) + frames
    up, direct, markers = upstream_of(stage_dir), True, {}
    while up:
        for name in ["meta.json"] + (["final.restart"] if direct else []):
            path = os.path.join(up, name)
            if not os.path.exists(path):
                raise SystemExit(f"pack_state: {path}: expected the finished upstream stage's "
                                 f"{name}, not found")
            files.append(path)
        files += glob.glob(os.path.join(up, "done*"))
        results, marker = upstream_results(up)
        files += results
        markers.update(marker)
        up, direct = upstream_of(up), False
    return files, markers


# What make builds from a stage's dumps and a case needs of its upstream (the NV control's
# profiles, balance and flow curves; a neighbour's, for VIB_FROM): they travel in place
# of the dumps, with the marker (dumps/PRUNED.txt, as make prune-dumps leaves) that tells
# make they cannot be rebuilt.
RESULTS = ("profiles.*", "balance.csv", "bulk.csv", "flowcurve*", "network*", "flow-check*",
           "steady.*", BULK_SERIES)


def upstream_results(up):
    """The result files of an upstream stage that dumped, and {marker path: text}."""
    if not dump_frames(up) and not os.path.exists(os.path.join(up, "dumps", "PRUNED.txt")):
        return [], {}
    if not os.path.exists(os.path.join(up, "profiles.csv")):
        raise SystemExit(f"pack_state: {up}/profiles.csv: expected the upstream stage's "
                         "profiles (its dumps do not travel): run its make target (e.g. make "
                         "flow ...) first, then pack")
    results = sorted({f for pattern in RESULTS for f in glob.glob(os.path.join(up, pattern))})
    marker = os.path.join(up, "dumps", "PRUNED.txt")
    if os.path.exists(marker):
        return results + [marker], {}
    text = (f"{len(dump_frames(up))} frames not packed by workflow/pack_state.py on "
            f"{time.strftime('%Y-%m-%d %H:%M')}; the stage's outputs travelled instead\n")
    return results, {marker: text}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage_dir")
    p.add_argument("--runs", required=True, help="the RUNS directory the paths are relative to")
    p.add_argument("-o", "--output", required=True, help="STATE.tar.xz")
    p.add_argument("--with-dumps", action="store_true",
                   help="pack the newest restart and the frames dumped before it")
    p.add_argument("--chutepost", default=os.path.join(ROOT, "build", "postproc", "chutepost"),
                   help="for a CYCLES=auto case's bulk series (default: this checkout's build)")
    a = p.parse_args(argv)
    runs = os.path.abspath(a.runs)
    files, markers = files_to_pack(os.path.abspath(a.stage_dir), a.with_dumps, a.chutepost)
    files = [os.path.abspath(f) for f in files]
    outside = [f for f in files + list(markers) if not os.path.abspath(f).startswith(runs + os.sep)]
    if outside:
        raise SystemExit(f"pack_state: {outside[0]} is not under --runs {runs}")
    with atomic_path(a.output) as tmp, tarfile.open(tmp, "w:xz") as tar:
        for f in files:
            tar.add(f, arcname=os.path.relpath(f, runs))
        for path, text in markers.items():
            info = tarfile.TarInfo(os.path.relpath(os.path.abspath(path), runs))
            data = text.encode()
            info.size, info.mtime, info.mode = len(data), time.time(), 0o644
            tar.addfile(info, io.BytesIO(data))
    size = os.path.getsize(a.output)
    print(f"pack_state: {len(files) + len(markers)} files, {size / 1e6:.1f} MB -> {a.output} "
          f"(restore: tar -xJf {a.output} -C RUNS)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
