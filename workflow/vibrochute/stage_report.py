"""What a finished stage folder says about itself: how it started, how long it ran and
what it cost (LIGGGHTS' loop lines over all its logs), whether it was steady, and its
bulk series (bulk.csv and bulk-cycle.csv of chutepost profiles). Read by the report and the preset table."""
import math
import os

from .files import load_json
from .params import BadParameter, neighbour_of, number, phase_locking
from .profiles import phase_rows, read_csv
from .stagedir import held_steps, stage_finished, stopped
from .steady_test import by_equivalence_test
from .flow_criterion import STATIC_KE, STATIC_U, at_rest_since
from .thermo import loop_totals, stage_thermo


def start_of(vib_from):
    """A vibrated case's start as the run table writes it: NV, f = F (the neighbouring
    frequency's final state) or f = F, N phases (the same or another f at another phase
    resolution: VIB_FROM=F-nN)."""
    try:
        neighbour = neighbour_of(vib_from)
    except BadParameter:
        return f"vib_from {vib_from} (not understood)"
    if neighbour is None:
        return "NV"
    freq, nphase = neighbour
    return f"f = {freq}" + (f", {nphase} phases" if nphase else "")


def stage_summary(stage_dir):
    """One run-table row's facts of a stage folder (None when it has not finished:
    vibrochute.stagedir.stage_finished). t0_run is its final step times dt; t0_integrated
    every step its runs integrated (replays after interruptions count), the time its
    cost bought."""
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if not stage_finished(stage_dir, meta):
        return None
    out = dict(costs(stage_dir, meta), meta=meta, ran_t0=(meta.get("final_step") or 0) * float(meta.get("dt") or 0))
    if meta["stage"] in ("base", "bed"):
        out["start"], out["steady"] = "", ""
    elif meta["stage"] == "flow":
        check = load_json(os.path.join(stage_dir, "flow-check.json"))
        warm = meta.get("warm_start", {})
        out["start"] = warm.get("kind", "rest") if warm else "rest"
        out["steady"] = flow_state(check, short=True) if check else "not checked"
    else:
        vib_from = meta.get("params", {}).get("vib_from", "nv")
        out["start"] = start_of(vib_from)
        steady = load_json(os.path.join(stage_dir, "steady.json"))
        if steady and steady.get("steady"):
            # judged before the steady test became an equivalence test: docs/reproduction.md's
            # approach table checks it by the test in force
            earlier = steady.get("tests") and not by_equivalence_test(steady)
            out["steady"] = (f"steady from {steady['from_first_time']:.4g} t0"
                             + sampled_text(sampled_window(stage_dir, meta), early_sample(stage_dir, meta))
                             + (" (earlier test)" if earlier else ""))
        else:
            out["steady"] = "not steady" if steady else "not checked"
    return out


def sampled_window(stage_dir, meta):
    """(A, B) in t0: the frames the case's profiles averaged (profiles.json's first and
    last step times dt; a case resumed from a packed state samples from its first dump
    on), or None where the profiles do not say."""
    prof = load_json(os.path.join(stage_dir, "profiles.json")) or {}
    try:
        dt, first, last = float(meta["dt"]), float(prof["first_step"]), float(prof["last_step"])
    except (KeyError, TypeError, ValueError):
        return None
    return first * dt, last * dt


def sampled_text(window, early):
    """", sampled A-B t0", and the part of it before the steady start where there is one
    (early_sample)."""
    if window is None:
        return ""
    before = (f" (averaged from the earlier test's start, steady-earlier.json: {early['early']:.4g} of "
              f"{early['last'] - early['first']:.4g} t0 before the steady start)") if early else ""
    return f", sampled {window[0]:.4g}-{window[1]:.4g} t0{before}"


def early_sample(stage_dir, meta=None):
    """Where a case's profiles averaged from before the start of its steady window: a case
    judged again by the test in force after its dumps were gone (workflow/rejudge_steady.py)
    keeps the profiles averaged from the earlier test's start, a window the test in force
    does not pass (it starts each window at the earliest that passes). {first, last,
    steady_from, early (t0), shift: the relative change of the mean surface velocity over
    steady.csv's blocks from the steady start against from the sample's (None where the
    blocks do not say)}, or None when the sample begins at or after the steady start."""
    meta = meta if meta is not None else load_json(os.path.join(stage_dir, "meta.json")) or {}
    steady = load_json(os.path.join(stage_dir, "steady.json")) or {}
    window = sampled_window(stage_dir, meta)
    if window is None or not steady.get("steady"):
        return None
    start = steady["from_first_time"]
    if start - window[0] <= 1e-6 * max(1.0, abs(start)):
        return None
    blocks = read_csv(os.path.join(stage_dir, "steady.csv")) if os.path.exists(os.path.join(stage_dir, "steady.csv")) else []
    means = [[r["u_surface"] for r in blocks if r["time"] >= t - 1e-9] for t in (window[0], start)]
    shift = (sum(means[1]) / len(means[1])) / (sum(means[0]) / len(means[0])) - 1 if all(means) else None
    return {"first": window[0], "last": window[1], "steady_from": start, "early": start - window[0],
            "shift": shift}


def stage_dt(meta):
    """The step a stage runs at: dt_max for a flow stage, the phase-locked step for a
    vibrated one (None when its record cannot tell)."""
    params = meta.get("params", {})
    try:
        return number(params, "dt_max") if meta.get("stage") == "flow" else phase_locking(params)[0]
    except (BadParameter, ZeroDivisionError):
        return None


def costs(stage_dir, meta):
    """wall_s, core_s (loop time x ranks), atom_steps and t0_integrated of every run in
    the stage's logs so far."""
    totals = loop_totals(stage_dir)
    dt = stage_dt(meta)
    return {"wall_s": totals.wall, "core_s": totals.core_s, "atom_steps": totals.atom_steps,
            "t0_integrated": totals.steps * dt if dt else 0.0}


def not_finished(stage_dir):
    """Why a stage has no results: "not run", how far it got (its newest restart times
    its step): "unfinished at T t0" (running, stopped or given up), "not steady yet at T
    t0" (a CYCLES=auto case whose last steady test said no, or a flow whose last check
    did), "sampling at T t0" (a CYCLES=auto case found steady, still running), "stopped
    at MAX_TIME ..." (a CYCLES=auto case given up: stopped_text), or that it finished but
    was not post-processed."""
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if not meta:
        return "not run"
    if stage_finished(stage_dir, meta):
        return "finished, not post-processed"
    record = stopped(stage_dir, meta)
    if record:
        return stopped_text(record)
    dt = stage_dt(meta)
    if dt is None:
        return "unfinished"
    steps = held_steps(stage_dir)
    if not steps:
        return "started, no restart yet"
    held = f"{steps * dt:.4g} t0"
    flow = meta.get("stage") == "flow"
    verdict = load_json(os.path.join(stage_dir, "flow-check.json" if flow else "steady.json"))
    if verdict and not verdict.get("steady"):
        return f"not steady yet at {held}"
    return f"sampling at {held}" if verdict and not flow else f"unfinished at {held}"


def stopped_text(record):
    """What a case stopped at its MAX_TIME had (vibrochute.stagedir.stopped)."""
    had = (f"steady, {record['sampled_t0']:.4g} of {record['sample_time']:.4g} t0 sampled" if record["steady"]
           else "not steady")
    return f"stopped at MAX_TIME {record['max_time']:.4g} t0: {had} after {record['ran_t0']:.4g} t0"


# chutepost steady's equivalence test (postproc/src/cg/steady.hpp, cmd_steady.cpp): a
# kinetic energy's tolerance is twice the velocities', the volume fraction's at most 0.5 %
TOL_FACTOR = {"ke": 2.0}
MAX_REL_TOL = {"bvf": 0.005}


def window_check(verdict, rel_tol):
    """The series of a steady.json whose window fails chutepost steady's equivalence test
    at `rel_tol`: [(name, signed relative change, its SE or None when not known,
    tolerance)], [] when every series passes, None when rel_tol is 0 (no equivalence
    test). A steady.json the equivalence test wrote at this tolerance keeps its own
    verdicts (which know whether a bed was at rest). One written by the earlier test (no
    relative_drift_se) or at another tolerance is judged on its own numbers: the change's
    SE relative_drift / t (both from the same slope; not widened for the blocks'
    autocorrelation, which the earlier test did not measure, so a lower bound), the
    tolerance rel_tol x the series' factor, at most its cap; a bed at rest cannot be told
    from them (its relative numbers fail), nor a series whose t is 0 or missing or whose
    change is null (not known: fails)."""
    if not rel_tol:
        return None
    failing = []
    for name, t in sorted(verdict.get("tests", {}).items()):
        tol = min(rel_tol * TOL_FACTOR.get(name, 1.0), MAX_REL_TOL.get(name, math.inf))
        # the test in force wrote it at this tolerance (se_inflation: not the first
        # equivalence test's verdicts, which had an absolute floor and no cap)
        if "se_inflation" in t and verdict.get("criteria", {}).get("rel_tol") == rel_tol:
            if not t["steady"]:
                failing.append((name, signed(t), t.get("relative_drift_se"), t.get("tolerance") or tol))
            continue
        drift = signed(t)
        se = earlier_se(t) if drift is not None else None
        if drift is None or se is None or not (abs(drift) <= tol and se <= tol):
            failing.append((name, drift, se, tol))
    return failing


def earlier_se(test):
    """The change's SE of a test the earlier steady test wrote: relative_drift / t (both
    from the same slope); None where t is 0 or missing."""
    return test["relative_drift"] / test["t"] if test.get("t") else None


def signed(test):
    """A test's relative change signed by its slope (chutepost gives its size), None where
    chutepost wrote it as null (infinite: a mean of 0)."""
    if test.get("relative_drift") is None:
        return None
    return math.copysign(test["relative_drift"], test.get("slope") or 0.0)


def approach(stage_dir, every=100.0):
    """How a vibrated stage approached its steady state, from chutepost steady's block
    series (steady.csv: mean and surface velocity per block) and verdict (steady.json):
    [(block time, u_mean, u_surface)] about every `every` t0 and the last block; per
    velocity (u_mean, u_surface) the tested window's relative drift (signed: a falling
    mean drifts by a negative amount) and its SE (None where not known), or "at rest";
    the verdict and the steady.json; the window's last block time, its block count and the
    means of its first and second halves; None without them."""
    path, verdict = os.path.join(stage_dir, "steady.csv"), load_json(os.path.join(stage_dir, "steady.json"))
    if not os.path.exists(path) or not verdict:
        return None
    rows = read_csv(path)
    picked, t_next = [], 0.0
    for r in rows:
        if r["time"] >= t_next - 1e-9:
            picked.append((r["time"], r["u_mean"], r["u_surface"]))
            t_next = r["time"] + every
    if rows and picked[-1][0] != rows[-1]["time"]:
        picked.append((rows[-1]["time"], rows[-1]["u_mean"], rows[-1]["u_surface"]))
    drifts = {}
    for name in ("u_mean", "u_surface"):
        test = verdict.get("tests", {}).get(name, {})
        if test.get("at_rest"):
            drifts[name] = "at rest"
        elif test.get("slope") is not None and signed(test) is not None:
            drifts[name] = (signed(test), test.get("relative_drift_se", earlier_se(test)))
    window = rows[verdict["from_index"]:] if isinstance(verdict.get("from_index"), int) else []
    half = len(window) // 2
    halves = ({name: (sum(r[name] for r in window[:half]) / half, sum(r[name] for r in window[half:]) /
                      (len(window) - half)) for name in ("u_mean", "u_surface")} if half else {})
    return {"series": picked, "drifts": drifts, "steady": bool(verdict.get("steady")),
            "window_from": verdict.get("from_first_time"), "verdict": verdict,
            "window_end": rows[-1]["time"] if rows else None, "window_blocks": len(window),
            "halves": halves, "block_time": verdict.get("block_time")}


def bulk_at(stage_dir, phase_bin):
    path = os.path.join(stage_dir, "bulk.csv")
    if not os.path.exists(path):
        return None
    rows = phase_rows(read_csv(path), phase_bin)
    return rows[0] if rows else None


def flow_state(check, short=False):
    """A flow check's verdict in words: static, NOT steady, steady flow, or steady only
    within its error: a drift beyond the tolerance whose slope the (correlation-widened)
    standard error does not resolve, a slow creep's, which only an earlier criterion's
    flow-check.json can say (short: for a table cell)."""
    thermo = check.get("thermo", {})
    if thermo and all(v.get("static") for v in thermo.values()):
        return "static"
    if not check["steady"]:
        return "NOT steady"
    drifting = [(name, v) for name, v in thermo.items()
                if abs(v.get("relative_drift", 0.0)) > v.get("tolerance", float("inf"))]
    if not drifting:
        return "steady" if short else "steady flow"
    if short:
        return "steady within its error only"
    return ("steady within its error only (" + "; ".join(
        f"the {name} slope is {v['slope_over_se']:+.1f} SE, the SE {v['se_inflation']:.2g} times that of "
        "independent rows" for name, v in drifting) + ": the trend is not resolved, not shown to be absent)")


def nv_control(flow_stage):
    """How an NV control ended: its duration, start and the flow check's verdict with the
    thermo means of the checked window (None when it has not finished)."""
    s = stage_summary(flow_stage)
    if s is None:
        return None
    check = load_json(os.path.join(flow_stage, "flow-check.json"))
    text = f"{s['ran_t0']:.4g} t0 from {s['start']}"
    if not check:
        return text + "; not checked"
    ux = check.get("thermo", {}).get("u_x", {})
    lo, hi = check["window"]
    state = flow_state(check)
    text += f"; flow check over {lo:.4g}-{hi:.4g} t0: {state}"
    if state == "static":
        rows = stage_thermo(flow_stage)
        since = at_rest_since(rows)
        if since is None:
            return text
        # a bed at rest from its first logged row: its logs may not reach back to the start
        when = (f"at rest throughout its logged thermo rows (from {since:.4g} t0)" if since == rows[0][0]
                else f"at rest from {since:.4g} t0")
        return text + (f", {when} (every thermo row from then on below u_x {STATIC_U:g} (g d)^1/2 "
                       f"and KE {STATIC_KE:g} m g d)")
    return text + (f" (mean u_x {ux['mean']:.3g} (g d)^1/2, drift {100 * ux['relative_drift']:+.2f} %)" if ux else "")
