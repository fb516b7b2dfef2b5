#!/usr/bin/env python3
"""Check a case whole before its first stage runs: every stage still to run, with the
parameters it will run with, through the workflow's checks and the decks' own (LIGGGHTS
in check-only mode, workflow/vibrochute/decks.py). A bad FREQ, THETA or VARS is refused
in seconds, not after hours of base, bed and flow. make runs it before any stage
(workflow/mk/stages.mk, case-check); exit 0 when all pass, 2 with the first refusal.

    check_case.py [stage.py options ...] [--stage base] [--stage bed] [--flow THETA ...]
                  [--vibrate FREQ ...] [--theta THETA] [--gamma G] [--nphase N] [--cycles C]
"""
import argparse
import sys

from vibrochute.params import BadParameter, stage_params, validate


def checks(a):
    """(label, stage, extra --var items) of every stage to check."""
    out = [(s, s, []) for s in a.stage]
    out += [(f"flow theta={t}", "flow", [f"theta={t}"]) for t in a.flow]
    vib = [f"theta={a.theta}", f"Gamma={a.gamma}", f"nphase={a.nphase}"]
    vib += [f"cycles={a.cycles}"] if a.cycles else []
    out += [(f"vibrate freq={f}", "vibrate", vib + [f"freq={f}"]) for f in a.vibrate]
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scene", default="paper")
    p.add_argument("--accuracy", default="reference")
    p.add_argument("--var", action="append", default=[])
    p.add_argument("--mpirun", default="")  # accepted with stage.py's options; the checks run serially
    p.add_argument("--stage", action="append", default=[], choices=("base", "bed"))
    p.add_argument("--flow", action="append", default=[], metavar="THETA")
    p.add_argument("--vibrate", action="append", default=[], metavar="FREQ")
    p.add_argument("--theta", default="24")
    p.add_argument("--gamma", default="0.5")
    p.add_argument("--nphase", default="8")
    p.add_argument("--cycles", default="")
    a = p.parse_args(argv)
    for label, stage, extra in checks(a):
        try:
            validate(stage, stage_params(stage, a.scene, a.accuracy, a.var + extra))
        except BadParameter as exc:
            print(f"check_case ({label}): error: {exc}\n  nothing was run", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
