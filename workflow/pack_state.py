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
atoms and contacts of every frame). Post-processed files are never packed: make
rebuilds them.
"""
import argparse
import glob
import os
import sys
import tarfile
import time

from vibrochute.files import atomic_path, load_json
from vibrochute.stagedir import dump_frames, own_restarts, window_start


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


def restart_and_frames(stage_dir, with_dumps):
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


def files_to_pack(stage_dir, with_dumps=False):
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if meta is None:
        raise SystemExit(f"pack_state: {stage_dir}/meta.json: expected a stage directory "
                         "(written when a stage starts), found none")
    files = [os.path.join(stage_dir, "meta.json")]
    files += glob.glob(os.path.join(stage_dir, "log.lammps*"))
    files += glob.glob(os.path.join(stage_dir, "energy.txt*"))
    files += [os.path.join(stage_dir, n) for n in ("done",) if os.path.exists(os.path.join(stage_dir, n))]
    files += glob.glob(os.path.join(stage_dir, "done.*"))
    restart, frames = restart_and_frames(stage_dir, with_dumps)
    files += ([restart] if restart else []) + frames
    up, direct = upstream_of(stage_dir), True
    while up:
        for name in ["meta.json"] + (["final.restart"] if direct else []):
            path = os.path.join(up, name)
            if not os.path.exists(path):
                raise SystemExit(f"pack_state: {path}: expected the finished upstream stage's "
                                 f"{name}, not found")
            files.append(path)
        files += glob.glob(os.path.join(up, "done*"))
        up, direct = upstream_of(up), False
    return files


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage_dir")
    p.add_argument("--runs", required=True, help="the RUNS directory the paths are relative to")
    p.add_argument("-o", "--output", required=True, help="STATE.tar.xz")
    p.add_argument("--with-dumps", action="store_true",
                   help="pack the newest restart and the frames dumped before it")
    a = p.parse_args(argv)
    runs = os.path.abspath(a.runs)
    files = [os.path.abspath(f) for f in files_to_pack(os.path.abspath(a.stage_dir), a.with_dumps)]
    outside = [f for f in files if not f.startswith(runs + os.sep)]
    if outside:
        raise SystemExit(f"pack_state: {outside[0]} is not under --runs {runs}")
    with atomic_path(a.output) as tmp, tarfile.open(tmp, "w:xz") as tar:
        for f in files:
            tar.add(f, arcname=os.path.relpath(f, runs))
    size = os.path.getsize(a.output)
    print(f"pack_state: {len(files)} files, {size / 1e6:.1f} MB -> {a.output} "
          f"(restore: tar -xJf {a.output} -C RUNS)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
