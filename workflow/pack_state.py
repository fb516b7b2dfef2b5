#!/usr/bin/env python3
"""Pack what a stage needs to resume on another machine (or after its scratch space is
wiped) into one compressed tar: its meta.json, logs and newest restart, and of every
stage upstream the stamp, meta.json and logs (and the direct upstream's final.restart,
which stage.py checks). Paths are relative to RUNS, modification times kept, so that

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
(bulk_series.csv), which is brought up to date from the dumps, cut at the newest
restart and packed with it; the resumed case samples its SAMPLE_TIME from the frames
it dumps itself (workflow/auto_cycles.py counts only what is dumped). A finished stage
that dumped (the NV control a case needs, a finished case) travels with its results
(profiles, balance, flow curves, networks) in place of its dumps, and the marker make
prune-dumps leaves (dumps/PRUNED.txt), so that make does not try to rebuild them; a
running stage's own post-processed files are not packed (make rebuilds them).
"""
import argparse
import io
import os
import sys
import tarfile
import time

from vibrochute.files import atomic_path
from vibrochute.layout import ROOT
from vibrochute.state_pack import files_to_pack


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
    files, generated = files_to_pack(os.path.abspath(a.stage_dir), a.with_dumps, a.chutepost)
    files = [os.path.abspath(f) for f in files]
    outside = [f for f in files + list(generated) if not os.path.abspath(f).startswith(runs + os.sep)]
    if outside:
        raise SystemExit(f"pack_state: {outside[0]} is not under --runs {runs}")
    with atomic_path(a.output) as tmp, tarfile.open(tmp, "w:xz") as tar:
        for f in files:
            tar.add(f, arcname=os.path.relpath(f, runs))
        for path, text in generated.items():
            info = tarfile.TarInfo(os.path.relpath(os.path.abspath(path), runs))
            data = text.encode()
            info.size, info.mtime, info.mode = len(data), time.time(), 0o644
            tar.addfile(info, io.BytesIO(data))
    size = os.path.getsize(a.output)
    print(f"pack_state: {len(files) + len(generated)} files, {size / 1e6:.1f} MB -> {a.output} "
          f"(restore: tar -xJf {a.output} -C RUNS)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
