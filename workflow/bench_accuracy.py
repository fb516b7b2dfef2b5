#!/usr/bin/env python3
"""Speed against error (make bench-accuracy): every knob that buys speed, measured.

Runs one scene (default: smoke, at the study's physics) at 24 degrees without vibration
(NV) and vibrated (f, Gamma below), once per setting of each knob, and compares each
with the reference (the study's contact parameters and time step):

  soften   contacts S times softer at the same restitution, kt/kn and dt/t_c
  dt       time step at the study's kn, from t_c/100 to near the stability limit
  domain   base width and length at the same depth, up to the study's 20 x 10, at the
           contacts of ACCURACY=fast (the full size at the study's contacts does not
           fit a session) and compared with the 20 x 10 run
  preset   the pipeline's ACCURACY presets (workflow/presets), each from its own base
  and, from the reference run's dumps alone: averaging length, dump cadence, and dump
  precision (the dumps rewritten at LIGGGHTS's default %g, 6 significant digits).

Quantities: surface velocity, depth-averaged velocity and bulk volume fraction (means
over the steady part of `chutepost steady` series, standard errors by blocking), the
sigma_zz profile (`chutepost profiles`), and the relative change of the surface
velocity under vibration. Cost: atom-steps and loop time from LIGGGHTS (meta.json).
Writes docs/measured/accuracy.md, its CSV tables and PNG figures (gnuplot). Runs are
kept under --runs and reused: a rerun only computes what is missing.

    python3 workflow/bench_accuracy.py [--runs runs/bench-accuracy] [--scene smoke]
        [--mpirun "mpirun -np 2"] [--knobs soften,dt,domain,preset]
"""
import argparse
import os

from vibrochute.accuracy_bench import measure
from vibrochute.accuracy_report import report
from vibrochute.layout import ROOT


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", default=os.path.join("runs", "bench-accuracy"))
    p.add_argument("--scene", default="smoke")
    p.add_argument("--mpirun", default="mpirun -np 2")
    p.add_argument("--chutepost", default=os.path.join(ROOT, "build", "postproc", "chutepost"))
    p.add_argument("--knobs", default="soften,dt,domain,preset")
    p.add_argument("--flow-time", type=float, default=250.0, help="NV flow per case, t0")
    p.add_argument("--sample-time", type=float, default=200.0, help="its dumped final stretch, t0")
    p.add_argument("--dump-interval", type=float, default=0.5, help="NV dump cadence, t0")
    p.add_argument("--frames-per-block", type=int, default=10)
    p.add_argument("--freq", type=float, default=0.2)
    p.add_argument("--gamma", type=float, default=0.5)
    p.add_argument("--cycles", type=int, default=30)
    p.add_argument("--energy-cycles", type=int, default=6, help="cycles of the energy budget run")
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "measured", "accuracy.md"))
    a = p.parse_args()
    report(a, *measure(a))


if __name__ == "__main__":
    main()
