#!/usr/bin/env python3
"""Check a case whole before its first stage runs: every stage still to run, with the
parameters it will run with, through the workflow's checks and the decks' own (LIGGGHTS
in check-only mode, workflow/vibrochute/decks.py). A bad FREQ, THETA or VARS is refused
in seconds, not after hours of base, bed and flow. make runs it before any stage
(workflow/mk/stages.mk, case-check); exit 0 when all pass, 2 with the first refusal.

    check_case.py [stage.py options ...] [--stage base] [--stage bed] [--flow THETA ...]
                  [--vibrate FREQ ...] [--theta THETA] [--gamma G] [--nphase N] [--cycles C]
                  [--vib-from VIB_FROM] [--neighbour THETA=STAMP ...]

--vib-from: make's VIB_FROM, refused unless F or F-nN; --neighbour: the stamp of the case
a VIB_FROM=F-nN start needs at angle THETA (make has no rule for a case at another
NPHASE), refused with the command that makes it when it is missing.
"""
import argparse
import os
import sys

from vibrochute.params import BadParameter, neighbour_of, stage_params, validate


def neighbour_missing(vib_from, gamma, theta, stamp):
    """The refusal of a VIB_FROM=F-nN start whose case has not finished, or None."""
    if os.path.exists(stamp):
        return None
    freq, nphase = neighbour_of(vib_from)
    cycles = os.path.basename(stamp)[len("done.c"):]
    return (f"VIB_FROM={vib_from}: no finished case {os.path.dirname(stamp)} (no {os.path.basename(stamp)}): "
            f"run it first, e.g. make run THETA={theta} FREQ={freq} NPHASE={nphase} CYCLES={cycles} "
            f"GAMMA={gamma} with this call's SCENE, MODE, ACCURACY, SEED and VARS")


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
    p.add_argument("--vib-from", default="")
    p.add_argument("--neighbour", action="append", default=[], metavar="THETA=STAMP")
    a = p.parse_args(argv)
    try:
        neighbour_of(a.vib_from)
        for item in a.neighbour:
            refusal = neighbour_missing(a.vib_from, a.gamma, *item.split("=", 1))
            if refusal:
                print(f"check_case: error: {refusal}\n  nothing was run", file=sys.stderr)
                return 2
    except BadParameter as exc:
        print(f"check_case: error: {exc}\n  nothing was run", file=sys.stderr)
        return 2
    for label, stage, extra in checks(a):
        try:
            validate(stage, stage_params(stage, a.scene, a.accuracy, a.var + extra))
        except BadParameter as exc:
            print(f"check_case ({label}): error: {exc}\n  nothing was run", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
