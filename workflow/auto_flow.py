#!/usr/bin/env python3
"""Run an NV flow stage until it is steady over its NV sample window (FLOW_TIME=auto).

Runs the flow stage (workflow/stage.py) to its flow_time, asks workflow/flow_check.py
whether the last nv_sample_time is steady, and while it is not, continues the stage
(stage.py --extend) by --chunk t0 and asks again; gives up with exit 5 past --max t0
(the run so far is kept). The NV dumps of the last window found not steady are kept
until a later window has been checked (a verdict near the threshold may be worth a second
look); older windows' dumps are deleted (each is a large set of frames that no result
uses); every check's report stays as flow-check.t<T>.md. Resumable like any stage: an interrupted run continues to
the flow_time it was asked for last.

    auto_flow.py --dir DIR --chutepost BIN [--chunk 500] [--max 6000] [stage.py flow options ...]
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys

from vibrochute.files import load_json, write_atomic
from vibrochute.layout import ROOT
from vibrochute.stagedir import dumps_pruned


def stage(a, stage_args, flow_time=None, extend=False):
    """stage.py flow; without flow_time, stage.py takes the scene's (or the user's --var)."""
    cmd = [sys.executable, os.path.join(ROOT, "workflow", "stage.py"), "flow", "--dir", a.dir, *stage_args]
    if flow_time is not None:
        cmd += ["--var", f"flow_time={flow_time:g}"]
    return subprocess.run(cmd + (["--extend"] if extend else [])).returncode


def check(a):
    """flow_check.py's exit code (0 steady, 1 not, 2 bad input); keeps its report per T."""
    rc = subprocess.run([sys.executable, os.path.join(ROOT, "workflow", "flow_check.py"), a.dir,
                         "--chutepost", a.chutepost], stdout=subprocess.DEVNULL).returncode
    meta = load_json(os.path.join(a.dir, "meta.json"))
    report = os.path.join(a.dir, "flow-check.md")
    if rc in (0, 1) and os.path.exists(report):
        shutil.copyfile(report, os.path.join(a.dir, f"flow-check.t{float(meta['params']['flow_time']):g}.md"))
    return rc


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dir", required=True)
    p.add_argument("--chutepost", required=True)
    p.add_argument("--chunk", type=float, default=500.0, help="t0 added per extension")
    p.add_argument("--max", type=float, default=6000.0, help="give up past this flow_time, t0")
    p.add_argument("--stamp")
    a, stage_args = p.parse_known_args()
    if a.chunk <= 0 or a.max <= 0:
        sys.exit("auto_flow: --chunk and --max must be > 0")
    if dumps_pruned(a.dir):
        # its NV dumps are gone: a flow check would find no window and extend a finished flow
        sys.exit(f"auto_flow: {a.dir}: its dumps were pruned (dumps/PRUNED.txt): a finished "
                 "flow, not run again (to run it anew, remove the folder)")
    label = f"[auto {os.path.relpath(a.dir)}]"
    # the flow_time asked last (an interrupted extension continues to it), else the
    # scene's or the user's
    meta = load_json(os.path.join(a.dir, "meta.json"))
    rc = stage(a, stage_args, float(meta["params"]["flow_time"]) if meta else None)
    superseded = []  # dump folders of windows found not steady, oldest first
    while rc == 0:
        flow_time = float(load_json(os.path.join(a.dir, "meta.json"))["params"]["flow_time"])
        verdict = check(a)
        if verdict == 0:
            print(f"{label} steady over the last NV window at flow_time {flow_time:g} t0", file=sys.stderr)
            if a.stamp:
                write_atomic(a.stamp, f"steady at flow_time {flow_time:g}\n")
                # the check describes the stamped state: not older than the stamp, so that
                # make does not run it again (workflow/mk/findings.mk)
                for name in ("flow-check.json", "flow-check.md"):
                    os.utime(os.path.join(a.dir, name))
            return 0
        if verdict != 1:
            return verdict
        longer = flow_time + a.chunk
        if longer > a.max:
            print(f"{label} not steady at flow_time {flow_time:g} t0 and --max {a.max:g} reached; stopping "
                  f"(the run is kept: raise FLOW_MAX to go on; reports flow-check.t*.md)", file=sys.stderr)
            return 5
        print(f"{label} not steady at flow_time {flow_time:g} t0; continuing to {longer:g}", file=sys.stderr)
        before = set(glob.glob(os.path.join(a.dir, "dumps.before*")))
        rc = stage(a, stage_args, longer, extend=True)
        superseded += sorted(set(glob.glob(os.path.join(a.dir, "dumps.before*"))) - before)
        for old in superseded[:-1]:
            shutil.rmtree(old)
        superseded = superseded[-1:]
    return rc


if __name__ == "__main__":
    sys.exit(main())
