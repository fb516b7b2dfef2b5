"""The thermo part of the steady-flow criterion (workflow/flow_check.py, docs/pipeline.md
"Default flow duration"): the straight-line trend of the mean x velocity and of the
kinetic energy per particle over a window, every thermo row of it, the slope's standard
error from a blocking analysis of the residuals (the flow remembers its state far longer
than a thermo interval); steady when the slope changes the quantity by less than a
tolerance of its mean in a window whose error resolves that tolerance (the change's SE at
most the tolerance), or the bed is at rest.
flow_history.py applies the same test to window means of runs whose logs are gone."""
from .stats import trend

# The criterion's defaults (workflow/flow_check.py --u-tol, --ke-tol): a drift below
# 0.5 % of u_x and 1 % of KE over the window.
U_TOL, KE_TOL = 0.005, 0.01

# A bed at rest (19 degrees) has no flow to drift: below these it is steady as "static"
# (the bounds of tests/smoke/test_flow_states.py: u_x in sqrt(g d), KE in m g d).
STATIC_U, STATIC_KE = 1e-3, 1e-5


def trend_verdict(points, windows, width, tol, static):
    """Trend test of the (t, value) thermo rows of a stretch of `width` t0 (correlated:
    the slope's SE from the blocked residuals)."""
    fit = trend(points, correlated=True)
    drift = fit.slope * width / fit.mean if fit.mean else float("inf")
    drift_se = abs(fit.slope_se * width / fit.mean) if fit.mean else float("inf")
    significance = fit.significance
    at_rest = max(abs(v) for _, v in points) < static
    # the drift within the tolerance, in a window whose error resolves it (the drift's SE
    # at most the tolerance): a window too noisy for that, a slow creep's whose drift is
    # 25 +/- 22 %, shows nothing steady whatever its point estimate, and a drift beyond the
    # tolerance is not steady however insignificant. (Twice the SE would be a firmer
    # resolution, but a 200 t0 window of the 24 degree flow, which wanders by 0.3 % per
    # window, cannot give it at 0.5 %. An SE without a blocking plateau, flagged, is a
    # lower bound: the resolution then rests on it.) slope / SE is reported as evidence.
    resolves = drift_se <= tol
    steady = at_rest or (abs(drift) < tol and resolves)
    return {"windows": windows, "samples": len(points), "slope": fit.slope,
            "slope_se": fit.slope_se, "se_inflation": fit.inflation, "se_plateau": fit.plateau,
            "slope_over_se": significance, "mean": fit.mean, "relative_drift": drift,
            "relative_drift_se": drift_se, "resolves_tolerance": resolves,
            "tolerance": tol, "static": at_rest, "steady": steady}


def at_rest_since(rows):
    """When a bed came to rest: the time of the first (time, ke, vx) thermo row from which
    on every row is below the static bounds (|u_x| < STATIC_U, KE < STATIC_KE); None when
    the last row is not. A bed that stops, creeps again and stops counts from the last stop."""
    since = None
    for t, ke, vx in rows:
        if abs(vx) < STATIC_U and ke < STATIC_KE:
            since = t if since is None else since
        else:
            since = None
    return since


def window_means(rows, t_from, t_to, every):
    """{window end: (mean u_x, mean KE)} of (time, ke, vx) rows over windows of `every` t0
    from t_from (exclusive) to t_to, whole windows only."""
    n = int(round((t_to - t_from) / every))
    sums = [[0.0, 0.0, 0] for _ in range(n)]
    for t, ke, vx in rows:
        k = int((t - t_from - 1e-9) // every)
        if t > t_from + 1e-9 and 0 <= k < n:
            sums[k][0] += vx
            sums[k][1] += ke
            sums[k][2] += 1
    return {t_from + (k + 1) * every: (s[0] / s[2], s[1] / s[2]) for k, s in enumerate(sums) if s[2]}


def thermo_criterion(rows, t_from, t_to, every, u_tol, ke_tol):
    """Criterion 1 over (t_from, t_to]: {series: verdict}, or an error text."""
    sel = window_means(rows, t_from, t_to, every)
    if len(sel) < 4:
        return None, (f"{len(sel)} windows of {every:g} t0 in the sample window {t_from:g}-{t_to:g} "
                      "t0; need at least 4 (a smaller --every)")
    width = t_to - t_from
    inside = [(t, ke, vx) for t, ke, vx in rows if t_from + 1e-9 < t <= t_to + 1e-9]
    ux = [(t, vx) for t, _, vx in inside]
    ke = [(t, k) for t, k, _ in inside]
    return {"u_x": trend_verdict(ux, len(sel), width, u_tol, STATIC_U),
            "ke": trend_verdict(ke, len(sel), width, ke_tol, STATIC_KE)}, None


def dumps_verdict(thermo, dumps):
    """Criterion 2's verdict from chutepost steady's tests on the NV dumps. A bed at rest by
    criterion 1 (every thermo series static) passes it on its other series without its KE:
    a resting bed's KE, 1e-9 of a flow's, decays as its last contact vibrations die out (paper
    scene, stiff preset, 19 degrees: KE 6e-9 m g d falling by 2.6 SE over 352-552 t0, u_x
    -3e-8, BVF flat) and has no flow to be steady in."""
    if thermo and all(v["static"] for v in thermo.values()):
        return all(v["steady"] for name, v in dumps["tests"].items() if name != "ke")
    return dumps["steady"]
