#!/usr/bin/env python3
"""Judge finished CYCLES=auto cases again by the steady test in force, on the bulk series
each keeps, where their dumps are gone (pruned, or packed from another machine) and
make does not judge them again (vibrochute.rejudge). The earlier verdict is kept as
steady-earlier.json; the profiles stay as sampled, and the report compares their window
with the new steady start.

    python3 workflow/rejudge_steady.py STAGE_DIR... --chutepost BIN
"""
import argparse
import sys

from vibrochute.rejudge import CannotRejudge, rejudge, verdict_text


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stages", nargs="+", metavar="STAGE_DIR", help="a finished vibrate stage folder")
    p.add_argument("--chutepost", required=True, help="the chutepost binary")
    a = p.parse_args()
    failed = 0
    for stage_dir in a.stages:
        try:
            earlier, now, changed = rejudge(stage_dir, a.chutepost)
        except CannotRejudge as exc:
            print(f"rejudge_steady: {exc}", file=sys.stderr)
            failed += 1
            continue
        told = f"earlier {verdict_text(earlier)}" if changed else "unchanged: the test in force's verdict"
        print(f"{stage_dir}: {verdict_text(now)} ({told})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
