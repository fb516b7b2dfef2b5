#!/usr/bin/env python3
"""Delete the dumps of finished, post-processed stages (make prune-dumps): a paper case
dumps about 10 MB per frame, and the profiles, networks and figures are what the reports
use. A stage is pruned only when it is done and its profiles.csv (and network.csv, when
it dumped contacts) are newer than its last dump; dumps/PRUNED.txt then says what was
deleted, and the dumps of superseded NV windows (dumps.before<step>/, kept by
FLOW_TIME=auto and --extend) go with them; make no longer re-runs the stage's profiles when chutepost changes (to
post-process again, run the stage again). Exit 0; 1 when a stage named was not pruned.

    prune_dumps.py STAGE_DIR ... [--dry-run]
"""
import argparse
import glob
import os
import shutil
import sys
import time

from vibrochute.files import load_json, write_atomic
from vibrochute.stagedir import dump_frames


def prunable(stage_dir):
    """(frames, their files) when the stage may be pruned, else (None, why not)."""
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if not meta or meta.get("status") != "done":
        return None, "not a finished stage"
    frames = dump_frames(stage_dir)
    if not frames:
        return None, "no dumps"
    files = [f for paths in frames.values() for f in paths]
    newest = max(os.path.getmtime(f) for f in files)
    needed = ["profiles.csv"] + (["network.csv"] if any("contacts." in f for f in files) else [])
    for name in needed:
        path = os.path.join(stage_dir, name)
        if not os.path.exists(path) or os.path.getmtime(path) < newest:
            return None, f"{name} missing or older than the dumps (post-process first)"
    return frames, files


def prune(stage_dir, dry_run):
    frames, files = prunable(stage_dir)
    if frames is None:
        print(f"prune_dumps: {stage_dir}: kept ({files})", file=sys.stderr)
        return False
    size = sum(os.path.getsize(f) for f in files)
    print(f"prune_dumps: {stage_dir}: {len(frames)} frames, {len(files)} files, {size / 1e9:.2f} GB"
          + (" (dry run)" if dry_run else " deleted"), file=sys.stderr)
    superseded = sorted(glob.glob(os.path.join(stage_dir, "dumps.before*")))
    if superseded:
        print(f"prune_dumps: {stage_dir}: superseded windows {', '.join(map(os.path.basename, superseded))}"
              + (" (dry run)" if dry_run else " deleted"), file=sys.stderr)
    if not dry_run:
        for f in files:
            os.remove(f)
        for folder in superseded:
            shutil.rmtree(folder)
        write_atomic(os.path.join(stage_dir, "dumps", "PRUNED.txt"),
                     f"{len(frames)} frames (steps {min(frames)}-{max(frames)}), {len(files)} files, "
                     f"{size} bytes deleted on {time.strftime('%Y-%m-%d %H:%M')} by "
                     "workflow/prune_dumps.py; the stage's outputs are kept\n")
    return True


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage_dirs", nargs="+")
    p.add_argument("--dry-run", action="store_true")
    a = p.parse_args(argv)
    results = [prune(d, a.dry_run) for d in a.stage_dirs]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
