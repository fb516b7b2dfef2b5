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
import csv
import io
import json
import math
import os
import shlex
import subprocess
import sys
import time

import numpy as np

from vibrochute import liggghts
from vibrochute.files import atomic_path, load_json, write_atomic
from vibrochute.layout import DECKS
from vibrochute.stats import blocking

# Study's particles (SPEC.md 1): d = 1, rho_p = 6/pi, so sqrt(rho_p d^3 / kn) scales rates.
RHO_P = 6 / math.pi
START = {"a_qs": 0.06, "a_int": 0.4, "b": 0.1}


# ---------------------------------------------------------------- the master curve
def scaled(phi, P_hat, g_hat, phi_c):
    """P*, g* of SPEC.md 7 and whether each point lies above phi_c."""
    dphi = np.abs(phi - phi_c)
    return P_hat / dphi ** (2 / 3), g_hat / dphi ** (4 / 3), phi > phi_c


def master(g_star, above, a_qs, a_int, b):
    below = 1.0 / (1.0 / (b * b * g_star ** 2) + 1.0 / (a_int * np.sqrt(g_star)))
    return np.where(above, a_qs + a_int * np.sqrt(g_star), below)


def residuals(pts, phi_c, logc):
    a_qs, a_int, b = np.exp(logc)
    P_star, g_star, above = scaled(pts["phi"], pts["P_hat"], pts["g_hat"], phi_c)
    return np.log(P_star) - np.log(master(g_star, above, a_qs, a_int, b))


def fit_constants(pts, phi_c, start=None, iters=60):
    """Levenberg-Marquardt on ln a_QS, ln a_int, ln b for a fixed phi_c; (logc, sum r^2)."""
    logc = np.log([start[k] for k in ("a_qs", "a_int", "b")]) if start else np.log(list(START.values()))
    r = residuals(pts, phi_c, logc)
    cost, lam = float(r @ r), 1e-3
    for _ in range(iters):
        J = np.empty((len(r), 3))
        for k in range(3):
            step = np.zeros(3)
            step[k] = 1e-6
            J[:, k] = (residuals(pts, phi_c, logc + step) - r) / 1e-6
        A, g = J.T @ J, J.T @ r
        improved = False
        while lam < 1e8:
            trial = np.clip(logc - np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), g), -12, 5)
            rt = residuals(pts, phi_c, trial)
            if float(rt @ rt) < cost:
                logc, r, improved = trial, rt, True
                cost, lam = float(rt @ rt), lam / 3
                break
            lam *= 4
        if not improved or abs(float(g @ g)) < 1e-20:
            break
    return logc, cost


def fit_at(pts, phi_c, start=None):
    """The constants and the mean squared ln misfit for one phi_c, leaving out the points
    closer to it than 0.002 (where the scaling diverges); None with fewer than 4 left."""
    keep = np.abs(pts["phi"] - phi_c) > 0.002
    if keep.sum() < 4:
        return None
    logc, cost = fit_constants({k: v[keep] for k, v in pts.items()}, phi_c, start)
    a_qs, a_int, b = np.exp(logc)
    return {"phi_c": float(phi_c), "a_qs": float(a_qs), "a_int": float(a_int), "b": float(b),
            "misfit": float(cost / keep.sum()), "points_used": int(keep.sum())}


def fit(pts, grid):
    """Best phi_c on the grid and the constants there."""
    best = None
    for phi_c in grid:
        trial = fit_at(pts, phi_c)
        if trial and (best is None or trial["misfit"] < best["misfit"]):
            best = trial
    if best is None:
        raise SystemExit("master_curve: fewer than 4 points away from every trial phi_c")
    return best


def misfit_at(pts, phi_c, constants):
    return fit_at(pts, phi_c, constants)["misfit"]


def bootstrap(pts, grid, n, seed=15485863):
    rng = np.random.default_rng(seed)
    m = len(pts["phi"])
    draws = []
    for _ in range(n):
        idx = rng.integers(0, m, m)
        sub = {k: v[idx] for k, v in pts.items()}
        try:
            draws.append(fit(sub, grid))
        except SystemExit:
            continue
    return {k: float(np.std([d[k] for d in draws], ddof=1)) if len(draws) > 1 else None
            for k in ("phi_c", "a_qs", "a_int", "b")}, len(draws)


# ---------------------------------------------------------------- one shear point
def point_dir(out, phi, rate):
    return os.path.join(out, f"phi{phi:.4f}-rate{rate:g}")


MIN_SAMPLES = 16  # stress samples after the transient, at the least


def blocked(values):
    """Mean and blocking-analysis SE of a sample series, and whether SE(L) levelled off."""
    b = blocking([float(x) for x in values])
    return float(np.mean(values)), b.se, b.plateau


def analyse(stress_path, transient):
    rows = []
    with open(stress_path) as fh:
        for n, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if len(fields) != 4:
                raise SystemExit(f"master_curve: {stress_path}:{n}: expected 4 columns "
                                 f"(step strain P tau), found {len(fields)}")
            rows.append([float(x) for x in fields[1:]])
    data = np.array(rows)
    if data.size == 0:
        raise SystemExit(f"master_curve: {stress_path}: no stress samples")
    kept = data[data[:, 0] >= transient]
    if len(kept) < MIN_SAMPLES:
        raise SystemExit(f"master_curve: {stress_path}: {len(kept)} samples after strain "
                         f"{transient}, expected at least {MIN_SAMPLES} (longer --strain?)")
    out = {"samples": int(len(kept)), "strain_sampled": float(kept[-1, 0] - kept[0, 0])}
    for name, series in (("P", kept[:, 1]), ("tau", kept[:, 2]), ("mu", kept[:, 2] / kept[:, 1])):
        out[name], out[name + "_se"], out[name + "_plateau"] = blocked(series)
    return out


# Homogeneity of the shear (decks/in.shear.lammps, profile.txt): on 2197 spheres
# (docs/measured/master-curve.md) the clustered, shear-banded points at phi = 0.50 have a
# density CV of 0.10-0.12 across 2 d layers, those from phi = 0.56 up 0.06 or less.
# Points past the limit are left out of the fit. R^2 of a straight u_x(y) is reported
# only: slow dense shear slips intermittently and bends single profiles without a band.
MAX_DENSITY_CV = 0.08


def analyse_profile(path, shear_start, dt, rate, transient):
    """Mean over the profiles after the transient of the layers' number-density coefficient
    of variation and of R^2 of a straight line through u_x(y)."""
    snapshots, step, rows = [], None, []
    with open(path) as fh:
        for n, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if len(fields) == 3:
                if step is not None:
                    snapshots.append((step, np.array(rows)))
                step, rows = int(fields[0]), []
            elif len(fields) == 5 and step is not None:
                rows.append([float(x) for x in fields[1:]])
            else:
                raise SystemExit(f"master_curve: {path}:{n}: expected 'step chunks count' or "
                                 f"'chunk y count vx density', found {len(fields)} columns")
    if step is not None:
        snapshots.append((step, np.array(rows)))
    cv, r2 = [], []
    for step, layer in snapshots:
        if (step - shear_start) * dt * rate < transient + 0.5 or len(layer) < 3:
            continue
        y, vx, rho = layer[:, 0], layer[:, 2], layer[:, 3]
        fit = np.polyval(np.polyfit(y, vx, 1), y)
        cv.append(rho.std() / rho.mean())
        r2.append(1 - np.var(vx - fit) / np.var(vx) if np.var(vx) > 0 else 0.0)
    if not cv:
        return {"density_cv": None, "profile_r2": None, "homogeneous": None}
    density_cv, profile_r2 = float(np.mean(cv)), float(np.mean(r2))
    return {"density_cv": density_cv, "profile_r2": profile_r2,
            "homogeneous": density_cv <= MAX_DENSITY_CV}


def shear_total(meta):
    """Steps of a shear point (compression, then shear), once the deck printed both."""
    if "compress_steps" in meta and "shear_steps" in meta:
        return int(meta["compress_steps"]) + int(meta["shear_steps"])
    return None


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


def printed_meta(log_path):
    """The VC-META values a point's LAMMPS log holds (None without a log)."""
    if not os.path.exists(log_path):
        return None
    out = {}
    with open(log_path, errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) >= 3 and parts[0] == "VC-META":
                out[parts[1]] = parts[2]
    return out if "compress_steps" in out else None


def point_result(a, d, identity, phi, rate, meta):
    """result.json of a point from its stress and profile files and the deck's VC-META."""
    stats = analyse(os.path.join(d, "stress.txt"), a.transient)
    stats.update(analyse_profile(os.path.join(d, "profile.txt"), int(meta["compress_steps"]),
                                 float(meta["dt"]), rate, a.transient))
    kn = float(meta["kn"])
    scale = math.sqrt(RHO_P * float(meta["diameter"]) ** 3 / kn)
    result = {"identity": identity, "phi": float(meta["final_vfrac"]), "rate": rate, "kn": kn,
              "natoms": int(float(meta["natoms"])), **stats,
              "P_hat": stats["P"] * float(meta["diameter"]) / kn, "P_hat_se": stats["P_se"] * float(meta["diameter"]) / kn,
              "g_hat": rate * scale}
    write_atomic(os.path.join(d, "result.json"), json.dumps(result, indent=2, sort_keys=True) + "\n")
    return result


# ---------------------------------------------------------------- reports
def write_reports(a, results, best, se, n_boot, sens):
    fields = ["phi", "rate", "g_hat", "P", "P_se", "P_hat", "P_hat_se", "tau", "tau_se", "mu", "mu_se",
              "samples", "strain_sampled", "density_cv", "profile_r2", "homogeneous"]
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(fields)
    for r in results:
        w.writerow([f"{r[k]:.8g}" if isinstance(r[k], float) else r.get(k) for k in fields])
    write_atomic(os.path.join(a.out, "master-curve-points.csv"), buf.getvalue())

    summary = {"command": " ".join(shlex.quote(x) for x in sys.argv),
               "convention": "P^ = P d / kn, g^ = gammadot sqrt(rho_p d^3 / kn), rho_p = 6/pi (SPEC.md 7)",
               "method": "constant-volume simple shear, Lees-Edwards (decks/in.shear.lammps)",
               "constants": best, "standard_errors": se, "bootstrap_fits": n_boot,
               "misfit_at_phi_c_pm_0.005": sens, "points": len(results),
               "natoms": results[0]["natoms"], "kn": results[0]["kn"]}
    write_atomic(os.path.join(a.out, "master-curve.json"), json.dumps(summary, indent=2, sort_keys=True) + "\n")

    def pm(k):
        return f"{best[k]:.4g} +/- {se[k]:.2g}" if se.get(k) is not None else f"{best[k]:.4g}"
    lines = ["# Master-curve constants of the chute's contacts (generated by workflow/master_curve.py)", "",
             f"Command: `{summary['command']}`.", "",
             f"Constant-volume simple shear of {results[0]['natoms']} spheres (Lees-Edwards, "
             f"decks/in.shear.lammps, kn = {results[0]['kn']:g}); stresses averaged after strain "
             f"{a.transient:g} of {a.strain:g}, standard errors by blocking (vibrochute/stats.py).", "",
             "| constant | value +/- bootstrap SE |", "|---|---|",
             f"| phi_c | {pm('phi_c')} |", f"| a_QS | {pm('a_qs')} |", f"| a_int | {pm('a_int')} |",
             f"| b | {pm('b')} |", "",
             f"Mean squared ln misfit {best['misfit']:.4g} over {best['points_used']} points "
             f"({n_boot} bootstrap refits); at phi_c - 0.005: {sens['minus']:.4g}, at phi_c + 0.005: "
             f"{sens['plus']:.4g}.", "",
             "| phi | gammadot / t0^-1 | g^ | P^ | mu = tau / P | P* | g* | branch | density CV, u_x R^2 |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        Ps, gs, above = scaled(np.array(r["phi"]), r["P_hat"], r["g_hat"], best["phi_c"])
        lines.append(f"| {r['phi']:.4f} | {r['rate']:g} | {r['g_hat']:.3g} | {r['P_hat']:.3g} +/- "
                     f"{r['P_hat_se']:.1g} | {r['mu']:.3f} +/- {r['mu_se']:.3f} | {float(Ps):.3g} | "
                     f"{float(gs):.3g} | {'above' if above else 'below'} | {homogeneity(r)} |")
    if a.compare:
        lines += compare_section(a.compare, results)
    lines += ["", "Figure: `master-curve.png` (data: `master-curve-points.csv`)."]
    write_atomic(os.path.join(a.out, "master-curve.md"), "\n".join(lines) + "\n")
    plot(a.out, results, best)


def homogeneity(r):
    if r.get("density_cv") is None:
        return "not measured"
    verdict = "" if r["homogeneous"] else " **inhomogeneous: not fitted**"
    return f"{r['density_cv']:.3f}, {r['profile_r2']:.4f}{verdict}"


def compare_section(other_dir, results):
    """The points also run in another campaign (e.g. another system size), side by side."""
    other = {}
    for name in sorted(os.listdir(other_dir)) if os.path.isdir(other_dir) else []:
        path = os.path.join(other_dir, name, "result.json")
        if os.path.exists(path):
            with open(path) as fh:
                r = json.load(fh)
            other[(r["identity"]["phi"], r["identity"]["rate"])] = r
    common = [(r, other[(r["identity"]["phi"], r["identity"]["rate"])]) for r in results
              if (r["identity"]["phi"], r["identity"]["rate"]) in other]
    if not common:
        raise SystemExit(f"master_curve: --compare {other_dir}: no point in common")
    n_other = common[0][1]["natoms"]
    lines = ["", f"## The same points with {n_other} spheres (`{other_dir}`)", "",
             f"| phi | gammadot | P^ ({results[0]['natoms']}) | P^ ({n_other}) | ratio | mu ({results[0]['natoms']}) "
             f"| mu ({n_other}) |", "|---|---|---|---|---|---|---|"]
    for here, there in common:
        lines.append(f"| {here['phi']:.4f} | {here['rate']:g} | {here['P_hat']:.3g} +/- {here['P_hat_se']:.1g} | "
                     f"{there['P_hat']:.3g} +/- {there['P_hat_se']:.1g} | {here['P_hat'] / there['P_hat']:.3f} | "
                     f"{here['mu']:.3f} | {there['mu']:.3f} |")
    return lines


def plot(out, results, best):
    results = [r for r in results if r["homogeneous"] is not False]  # the fitted points
    phi = np.array([r["phi"] for r in results])
    Ps, gs, above = scaled(phi, np.array([r["P_hat"] for r in results]),
                           np.array([r["g_hat"] for r in results]), best["phi_c"])
    data = os.path.join(out, "master-curve.dat")
    g = np.logspace(-4, 3, 200)
    text = ""
    for sel in (~above, above):
        text += "".join(f"{x:.6g} {y:.6g}\n" for x, y in zip(gs[sel], Ps[sel])) + "\n\n"
    for flag in (False, True):
        curve = master(g, np.full(g.shape, flag), best["a_qs"], best["a_int"], best["b"])
        text += "".join(f"{x:.6g} {y:.6g}\n" for x, y in zip(g, curve)) + "\n\n"
    write_atomic(data, text)
    png = os.path.join(out, "master-curve.png")
    with atomic_path(png) as tmp:
        plot_master_curve(data, tmp, best)


def plot_master_curve(data, png, best):
    script = f"""set terminal pngcairo size 900,650
set output '{png}'
set logscale xy
set format x '10^{{%L}}'; set format y '10^{{%L}}'
set xlabel 'g* = gammadot (rho_p d^3/k_n)^{{1/2}} / |phi - phi_c|^{{4/3}}'
set ylabel 'P* = (P d / k_n) / |phi - phi_c|^{{2/3}}'
set title 'Simple shear, phi_c = {best["phi_c"]:.4f}, a_{{QS}} = {best["a_qs"]:.3g}, a_{{int}} = {best["a_int"]:.3g}, b = {best["b"]:.3g}'
set key left top
plot '{data}' index 0 with points pt 7 lc rgb '#1f77b4' title 'phi < phi_c', \\
     '' index 1 with points pt 5 lc rgb '#d62728' title 'phi > phi_c', \\
     '' index 2 with lines lw 2 lc rgb '#1f77b4' title 'master curve below phi_c', \\
     '' index 3 with lines lw 2 lc rgb '#d62728' title 'master curve above phi_c'
"""
    res = subprocess.run(["gnuplot"], input=script, text=True, capture_output=True)
    if res.returncode != 0:
        raise SystemExit(f"master_curve: gnuplot failed: {res.stderr.strip()}")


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
