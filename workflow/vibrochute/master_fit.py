"""The master curve of SPEC.md 7 and its fit: the scaled pressure and shear rate (P*, g*),
the curve's two branches, the constants a_QS, a_int, b fitted for a phi_c by
Levenberg-Marquardt on ln P*, the scan of phi_c and bootstrap standard errors. Used by
workflow/master_curve.py; no LAMMPS here."""
import numpy as np

from vibrochute import master_law

START = {"a_qs": 0.06, "a_int": 0.4, "b": 0.1}


def scaled(phi, P_hat, g_hat, phi_c):
    """P*, g* of SPEC.md 7 (vibrochute.master_law) and whether each point lies above phi_c."""
    return (*master_law.scaled(phi, P_hat, g_hat, phi_c), phi > phi_c)


def master(g_star, above, a_qs, a_int, b):
    """P* of the master curve at g*: the quasi-static branch above phi_c, else the inertial."""
    return np.where(above, master_law.quasi_static(g_star, a_qs, a_int), master_law.inertial(g_star, a_int, b))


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
