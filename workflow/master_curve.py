#!/usr/bin/env python3
"""Measure the master-curve constants of SPEC.md 7 (phi_c, a_QS, a_int, b) for the chute's
contacts from homogeneous simple shear at constant volume fraction (decks/in.shear.lammps,
Debian's LAMMPS), as Chialvo, Sun and Sundaresan (2012) did for theirs.

Every (phi, rate) point runs once into OUT/phi<phi>-rate<rate>/ (a finished point, with
the same parameters, is not run again; an interrupted one reruns from its start: points
take minutes); its pressure and shear stress are averaged after --transient strain, with
standard errors from the blocking analysis of the samples (vibrochute/stats.py; an
already-run point is re-analysed from its files, LAMMPS is not run again). Then the four constants are fitted to all
points by least squares on ln P* (scan of phi_c, Levenberg-Marquardt for the others),
with bootstrap standard errors and the misfit at phi_c +/- 0.005. Writes OUT/master-curve-points.csv,
OUT/master-curve.json, OUT/master-curve.md and OUT/master-curve.png.

    python3 workflow/master_curve.py --out RUNS/master-curve [--phis "0.54 0.6" --rates "0.1 1"
                                     --extra "0.62:0.03"]     (make master-curve)
"""
import argparse
import os
import shlex
import sys
import time

import numpy as np

from vibrochute import liggghts
from vibrochute.files import load_json
from vibrochute.layout import DECKS
from vibrochute.master_fit import bootstrap, fit, misfit_at
from vibrochute.master_report import write_reports
from vibrochute.shear_point import MAX_DENSITY_CV, point_dir, point_result, printed_meta, shear_total


def run_point(a, phi, rate, progress_label):
    d = point_dir(a.out, phi, rate)
    identity = {"phi": phi, "rate": rate, "strain": a.strain, "transient": a.transient,
                "n_side": a.n_side, "vars": sorted(a.var)}
    result_path = os.path.join(d, "result.json")
    old = load_json(result_path)
    if old and {k: v for k, v in old.get("identity", {}).items() if k != "blocks"} == identity:
        # run before with the same parameters: its files are analysed again (the analysis
        # may have changed since), LAMMPS is not run again
        printed = printed_meta(os.path.join(d, "log.lammps"))
        if printed and all(os.path.exists(os.path.join(d, f)) for f in ("stress.txt", "profile.txt")):
            return point_result(a, d, identity, phi, rate, printed), False
    os.makedirs(d, exist_ok=True)
    cmd = shlex.split(a.mpirun) + [a.lmp, "-in", os.path.join(DECKS, "in.shear.lammps"),
                                   "-log", os.path.join(d, "log.lammps"), "-echo", "none"]
    run_vars = {"deckdir": DECKS, "outdir": d, "phi": phi, "rate": rate, "strain": a.strain,
                "n_side": a.n_side}
    run_vars.update(dict(v.split("=", 1) for v in a.var))
    for k, v in run_vars.items():
        cmd += ["-var", k, str(v)]
    try:
        res = liggghts.run(cmd, progress_label, thermo=liggghts.SHEAR_THERMO, total_of=shear_total)
    except FileNotFoundError as e:
        raise SystemExit(f"master_curve: cannot start {e.filename}: expected Debian's LAMMPS "
                         "(package lammps, installed by workflow/install-deps.sh; --lmp names another)")
    if res.failed:
        raise SystemExit(f"master_curve: LAMMPS failed (exit {res.returncode}) for phi={phi} "
                         f"rate={rate}: {res.error}\n  full log: {os.path.join(d, 'log.lammps')}")
    return point_result(a, d, identity, phi, rate, res.meta), True






def numbers(text, name):
    try:
        vals = [float(x) for x in text.split()]
    except ValueError:
        raise SystemExit(f"master_curve: --{name} '{text}': expected numbers separated by spaces")
    if not vals:
        raise SystemExit(f"master_curve: --{name}: expected at least one number")
    return vals


def extra_points(text):
    points = []
    for item in text.split():
        phi, sep, rate = item.partition(":")
        try:
            points.append((float(phi), float(rate)))
        except ValueError:
            sep = ""
        if not sep:
            raise SystemExit(f"master_curve: --extra item '{item}': expected phi:rate, e.g. 0.62:0.03")
    return points


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("--phis", default="0.50 0.54 0.56 0.57 0.58 0.585 0.59 0.595 0.60 0.61 0.62")
    p.add_argument("--rates", default="0.3 1 3", help="shear rates, 1/t0 (every phi at each)")
    p.add_argument("--extra", default="0.62:0.03 0.64:0.03 0.64:0.3 0.64:1",
                   help="more points as phi:rate (slow rates deep in the quasi-static regime)")
    p.add_argument("--strain", type=float, default=6.0)
    p.add_argument("--transient", type=float, default=1.0, help="strain left out at the start")
    p.add_argument("--n-side", type=int, default=13, help="n_side^3 spheres (13: 2197)")
    p.add_argument("--bootstrap", type=int, default=200)
    p.add_argument("--lmp", default="lmp")
    p.add_argument("--mpirun", default="", help='launcher, e.g. "mpirun -np 2" (default: serial)')
    p.add_argument("--var", action="append", default=[], help="NAME=VALUE for the deck (e.g. kn=1e5)")
    p.add_argument("--compare", help="another campaign's OUT (e.g. another --n-side): its points side by side")
    a = p.parse_args(argv)
    phis, rates = numbers(a.phis, "phis"), numbers(a.rates, "rates")
    if a.transient >= a.strain:
        raise SystemExit(f"master_curve: --transient {a.transient} must be below --strain {a.strain}")
    if any("=" not in v for v in a.var):
        raise SystemExit("master_curve: --var expects NAME=VALUE")
    os.makedirs(a.out, exist_ok=True)
    todo = [(phi, rate) for phi in phis for rate in rates] + extra_points(a.extra)
    results, t_start = [], time.time()
    for k, (phi, rate) in enumerate(todo, 1):
        result, ran = run_point(a, phi, rate, f"shear {k}/{len(todo)} phi={phi:g} rate={rate:g}")
        results.append(result)
        print(f"[master-curve] point {k}/{len(todo)} phi={phi:g} rate={rate:g}: P^={result['P_hat']:.3g} "
              f"mu={result['mu']:.3f}{'' if ran else ' (done before)'}; {time.time() - t_start:.0f} s so far",
              file=sys.stderr)
    used = [r for r in results if r["homogeneous"] is not False]
    if len(used) < len(results):
        print(f"[master-curve] {len(results) - len(used)} points with inhomogeneous shear left out of "
              f"the fit (density CV across the gradient > {MAX_DENSITY_CV})", file=sys.stderr)
    pts = {k: np.array([r[k] for r in used]) for k in ("phi", "P_hat", "g_hat")}
    all_phis = [phi for phi, _ in todo]
    lo, hi = min(all_phis) + 0.003, max(all_phis) - 0.003
    grid = np.arange(lo, hi + 1e-9, 0.0005)
    best = fit(pts, grid)
    se, n_boot = bootstrap(pts, np.arange(lo, hi + 1e-9, 0.001), a.bootstrap)
    sens = {"minus": misfit_at(pts, best["phi_c"] - 0.005, best),
            "plus": misfit_at(pts, best["phi_c"] + 0.005, best)}
    write_reports(a, results, best, se, n_boot, sens)
    print(f"[master-curve] phi_c={best['phi_c']:.4f} a_QS={best['a_qs']:.4g} a_int={best['a_int']:.4g} "
          f"b={best['b']:.4g} -> {os.path.join(a.out, 'master-curve.md')}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
