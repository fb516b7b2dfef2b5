"""The study's findings (SPEC.md 8) as tests of a sweep's outputs (workflow/findings.py is
its command line).

Reads, for every angle, the NV control (thetaT/flow) and the vibrated cases
(thetaT/fF-GG-nN/vibrate): bulk.csv and bulk-cycle.csv (BNS, BVF, surface velocity, stress
ratio per phase and over the cycle), profiles.csv, balance.csv (A/B), network.csv (spanning
cluster, binary fraction) and flowcurve.json and flowcurve.csv; per finding the measured numbers with
their standard errors (block averages of the post-processor: bulk.csv's depth means and A/B
sums and bulk-cycle.csv's cycle means from the profiles' blocks, the correlation of bins and
phases in them; a velocity's cycle mean widened by the window scatter; where outputs lack
them (older or pruned stages), the phases' or bins' errors as independent for a velocity,
else as moving together: the mean of their SEs, an upper bound), the criterion that turns
the study's qualitative statement into a test, and the verdict: consistent, not
consistent, undecided or not measured (a case is missing). Every number in the report is
computed here; findings.md and findings.csv are written atomically.
"""
import csv
import io
import math
import os

from .casedata import (LOWER_BOUND_NOTE, STATIC_SPEED, VERDICTS, WITHIN_SE, Report, Run, Value,
                       both, cell, exceeds, extreme_near, fitted, fundamental, at_some_phase, highest_in_band, in_se,
                       mean_of_correlated, near, peak_of, phase_distance, phase_resolved, ratio,
                       read_rows, selection_bias, amplitude_threshold, unresolved_text, value_of)
from . import master_law
from .layout import case_dir, flow_dir
from .stage_report import not_finished
from .files import write_atomic


def bagnold_fit(nv):
    """u_x = c (H^a - (H - z)^a) over the bulk bins of the NV profile: the best exponent a,
    surface height H (searched across the surface bin) and R^2."""
    rows = [r for r in nv.profiles if int(r["phase_bin"]) == 0]
    bins = nv.bulk_bins(0)
    top = min(bins[-1] + 1, len(rows) - 1)  # the surface bin, above the highest bulk bin
    pts = [(rows[k]["z_mid"], rows[k]["ux"]) for k in bins]
    best = None
    for j in range(21):
        h = rows[top]["z_lo"] + j * (rows[top]["z_hi"] - rows[top]["z_lo"]) / 20
        for i in range(301):
            a = 0.5 + i * 0.01
            xs = [h ** a - (h - z) ** a for z, _ in pts]
            c = sum(x * u for x, (_, u) in zip(xs, pts)) / sum(x * x for x in xs)
            rss = sum((u - c * x) ** 2 for x, (_, u) in zip(xs, pts))
            if best is None or rss < best[0]:
                best = (rss, a, h)
    mu = sum(u for _, u in pts) / len(pts)
    tss = sum((u - mu) ** 2 for _, u in pts)
    return best[1], best[2], 1.0 - best[0] / tss if tss > 0 else float("nan")


def findings_19(rep, nv, cases, gamma):
    """19 degrees: static without vibration, mobilised by slow vibration (SPEC.md 8)."""
    if not nv.present:
        rep.missing("19", "NV: the bed is static", nv.path)
        return
    u_nv = nv.cycle_mean("u_surface")
    rep.add("19", "NV: the bed is static", f"u_surface = {u_nv}", f"|u_surface| < {STATIC_SPEED:g} (g d)^1/2",
            abs(u_nv.v) < STATIC_SPEED)
    speeds_19(rep, u_nv, {f: c.cycle_mean("u_surface") for f, c in cases.items() if c.present},
              sorted(f for f, c in cases.items() if not c.present))
    for f, c in sorted(cases.items()):
        if c.present:
            case_19(rep, f, c, nv, gamma)
        else:
            case_missing(rep, "19", f, c)


def speeds_19(rep, u_nv, speeds, absent=()):
    """The bed flows for f <= 1, faster as f falls, and hardly at f = 10. While some of the
    sweep's f <= 1 cases are absent, a finding about all of them is decided only by what
    the absent ones cannot change: a case that breaks it (not consistent), or for f = 10
    a case already fast enough (more cases only raise the fastest); else not measured."""
    a = "19"
    slow = sorted(f for f in speeds if f <= 1)
    gaps = [f for f in absent if f <= 1]
    pending = f"; not measured yet: {', '.join(f'f={f:g}' for f in gaps)}" if gaps else ""

    def so_far(ok):  # True needs every f <= 1
        return None if gaps and ok is not False else ok
    if slow:
        text = ", ".join(f"f={f:g}: {speeds[f]}" for f in slow)
        flows = all(speeds[f].v > max(u_nv.v + 3 * math.hypot(u_nv.se, speeds[f].se), STATIC_SPEED) for f in slow)
        rep.add(a, "vibrated at f <= 1 the bed flows", text + ("; flowing at each f measured" if flows and gaps
                                                               else "") + pending,
                f"u_surface > NV + 3 SE and > {STATIC_SPEED:g} at every f <= 1", so_far(flows))
    else:
        rep.missing(a, "vibrated at f <= 1 the bed flows", "cases with f <= 1")
    if len(slow) >= 2:
        steps = [(speeds[lo].v - speeds[hi].v, math.hypot(speeds[lo].se, speeds[hi].se))
                 for lo, hi in zip(slow, slow[1:])]
        rep.add(a, "faster as f falls", ", ".join(f"f={f:g}: {speeds[f]}" for f in slow) + pending,
                "u_surface falls by more than 2 SE from each f <= 1 to the next higher one",
                so_far(exceeds(steps)))
    if 10.0 in speeds and slow:
        fastest = max(speeds[f].v for f in slow)
        static = speeds[10.0].v < 0.1 * fastest
        rep.add(a, "at f = 10 nearly static",
                f"u_surface(f=10) = {speeds[10.0]}; fastest f <= 1: {fastest:.4g}{pending}",
                "u_surface(f=10) < 0.1 x the fastest f <= 1 case", static or (None if gaps else False))


def case_19(rep, f, c, nv, gamma):
    """One vibrated case at 19 degrees against its NV control."""
    a = "19"
    if f <= 1:
        u = c.series("u_surface")
        high, high_text = extreme_near(u, c.phases(), 0.5, PHASE_TOL)
        low, low_text = extreme_near(u, c.phases(), 0.0, PHASE_TOL, lowest=True)
        rep.add(a, f"f = {f:g}: velocity peaks near T/2, lowest near 0/T",
                f"u_surface: {high_text}; {low_text.split(' (')[0]}",
                "significant oscillation (fundamental > 3 SE), highest within 1/8 of 0.5 and lowest "
                "within 1/8 of 0 (each the parabola's vertex through its extreme bin)",
                None if high is None else both(high, low))
    bvf = c.series("BVF")
    dev = max(abs(v.v - nv.cycle_mean("BVF").v) for v in bvf)
    rep.add(a, f"f = {f:g}: volume fraction stays at the static value",
            f"max |BVF - BVF_NV| over phases = {dev:.3g} (NV {nv.cycle_mean('BVF')})", "< 0.01",
            dev < 0.01)
    if c.network is None:
        rep.missing(a, f"f = {f:g}: a force network spans the bed at all phases", os.path.join(c.path, "network.csv"))
    else:
        spans = [r["cluster_spans"] for r in c.network]
        rep.add(a, f"f = {f:g}: a force network spans the bed at all phases",
                f"spanning fraction of frames, lowest phase: {min(spans):.3g}", "> 0.5 at every phase",
                min(spans) > 0.5)
    if f <= 1:
        between_master_curves(rep, a, f, c)
    if f <= 1:
        # the study's reduced normal load, the 19 degree mechanism, is where the bed flows;
        # at f = 10 (nearly static) sound crosses the bed in about a period: no rigid-bed
        # scaling is claimed or expected there
        stress_scaling(rep, a, f, c, nv, gamma)
    mu_nv = nv.bulk_stress_ratio(0)
    mus = [c.bulk_stress_ratio(k) for k in range(len(c.bulk))]
    if mu_nv is None or mu_nv.v == 0 or None in mus:
        rep.missing(a, f"f = {f:g}: stress ratio about the same", "bulk bins with a stress ratio")
    else:
        # each phase's ratio to NV with its SE, as the balance's A/B: a change beyond 0.2
        # by less than 2 SE is undecided, not a miss
        changes = [ratio(m, mu_nv) for m in mus]
        worst = max(range(len(changes)), key=lambda k: abs(changes[k].v - 1))
        rep.add(a, f"f = {f:g}: stress ratio about the same",
                f"tau/s_zz NV {mu_nv}; max relative change {abs(changes[worst].v - 1):.4g} "
                f"(phase {c.phases()[worst]:g}: ratio to NV {changes[worst]})", "< 0.2 at every phase",
                both(*(near(x, 1.0, 0.2) for x in changes)))
    # the study's Fig. 7 shows the balance at the phases of the cycle: a balance broken at
    # T/4 and at 3T/4 in opposite senses has a cycle mean of 1, so each phase is held to it
    abs_ = [balance_ratio(c, k) for k in range(len(c.bulk))]
    if None in abs_ or not abs_:
        rep.missing(a, f"f = {f:g}: A/B close to 1", "bulk bins with A/B")
    else:
        worst = max(range(len(abs_)), key=lambda k: abs(abs_[k].v - 1))
        forces = [balance_ratio(c, k, "B_force") for k in range(len(c.bulk))]
        beside = ("" if None in forces else
                  f"; with a_z from the particles' forces (B_force) {min(x.v for x in forces):.4g} to "
                  f"{max(x.v for x in forces):.4g}")
        rep.add(a, f"f = {f:g}: A/B close to 1",
                f"A/B (sums over the bulk bins) per phase {min(x.v for x in abs_):.3g} to "
                f"{max(x.v for x in abs_):.3g}, farthest at phase {c.phases()[worst]:g}: {abs_[worst]}; "
                f"mean over phases {mean_of_correlated(abs_)}{beside}",
                "|A/B - 1| < 0.1 at every phase", both(*(near(x, 1.0, 0.1) for x in abs_)))
    if f <= 1:
        tangential_balance(rep, a, f, c, gamma)


def balance_ratio(c, k, b="B"):
    """A/B of phase bin k as the ratio of its bulk bins' sums, sum A / sum B: the normal
    momentum balance integrated over the bulk. A mean of the bins' own ratios is ruled by
    the bins where B = rho_p phi (g cos theta + a_z) nears 0, a bed in free flight (19
    degrees, f = 1: a_z = -0.99 g at 5T/8, bin ratios from -67 to 2), where the balance
    itself holds (its sums' ratio 1.01). bulk.csv's (chutepost profiles: its error from
    blocks of whole cycles) where the outputs have it; else from balance.csv, the bins'
    errors taken as moving together (sums of their SEs, an upper bound)."""
    column = {"B": "A_over_B", "B_force": "A_over_B_force"}[b]
    if c.bulk and column in c.bulk[k]:
        r = c.bulk[k]
        return value_of(r, column) if math.isfinite(r[column]) else None
    if c.balance and b not in c.balance[0]:
        return None  # a balance.csv written before chutepost balance had B_force
    summed = summed_ratio(c, k, "A", b)
    return summed[0] if summed else None


def summed_ratio(c, k, num, den):
    """(sum num / sum den over phase bin k's bulk bins of balance.csv, its SE from the bins'
    SEs summed (the bins as moving together), the bins' depths); None without such bins."""
    sel = c.bulk_rows(c.balance, k, (num, den), derivative=True) if c.balance else []
    if not sel:
        return None
    total = {x: sum(r[x] for r in sel) for x in (num, num + "_se", den, den + "_se")}
    return (ratio(Value(total[num], total[num + "_se"]), Value(total[den], total[den + "_se"])),
            {r["z_mid"] for r in sel})


def tangential_ratio(c, k):
    """C/D of phase bin k: sum C / sum D over its bulk bins, the tangential momentum
    balance over the bulk: bulk.csv's (chutepost profiles: its error from blocks of whole
    cycles, as A/B's) where the outputs have it; else from balance.csv, the bins' errors
    summed, as moving together, a lower bound where a bin's d sigma_zx / dz reached no
    blocking plateau (profiles.csv's dszx_dz_plateau 0); None without C and D."""
    if c.bulk and "C_over_D" in c.bulk[k]:
        return value_of(c.bulk[k], "C_over_D") if math.isfinite(c.bulk[k]["C_over_D"]) else None
    if not c.balance or "C" not in c.balance[0]:
        return None
    summed = summed_ratio(c, k, "C", "D")
    if summed is None:
        return None
    q, depths = summed
    unresolved = any(r.get("dszx_dz_plateau") == 0 for r in c.profiles or []
                     if int(r["phase_bin"]) == k and r["z_mid"] in depths)
    return Value(q.v, q.se, unresolved)


def tangential_balance(rep, a, f, c, gamma):
    """The study's Fig. 7 (its text, not SPEC 8): the stress ratio unchanged, the shear
    stress gradient follows the normal one, so C/D is about 0.5 at T/4 and 1.5 at 3T/4:
    the bed accelerates downslope over the first half cycle and decelerates over the
    second. Held, as the stresses are, to a rigid bed's 1 -+ Gamma / cos theta within 0.15."""
    name = f"f = {f:g}: tangential balance C/D about 0.5 at T/4, 1.5 at 3T/4"
    phases = c.phases()
    q = [tangential_ratio(c, phases.index(p)) if p in phases else None for p in (0.25, 0.75)]
    if None in q:
        rep.missing(a, name, os.path.join(c.path, "balance.csv") + " with C and D at phases 0.25 and 0.75")
        return
    lo, hi = rigid_bed_scaling(gamma, float(a))
    how = "SE from blocks of cycles" if c.bulk and "C_over_D" in c.bulk[0] else "SE the bins' SEs summed"
    rep.add(a, name, f"C/D (sums over the bulk bins, {how}): T/4 {q[0]}, 3T/4 {q[1]}",
            f"within 0.15 of a rigid bed's {lo:.3f} and {hi:.3f} (1 -+ Gamma / cos theta, as the stresses; "
            "the study states it at f = 0.1, other f are our extension)",
            both(near(q[0], lo, 0.15), near(q[1], hi, 0.15)))


def rigid_bed_scaling(gamma, theta):
    """BNS / BNS_NV at T/4 and 3T/4 of a bed moving rigidly with the base (SPEC.md 5):
    1 -+ Gamma / cos(theta), 0.471 and 1.529 at 19 degrees."""
    k = gamma / math.cos(math.radians(theta))
    return 1 - k, 1 + k


def stress_scaling(rep, a, f, c, nv, gamma):
    """BNS at T/4 and 3T/4 against NV and against a bed moving rigidly with the base."""
    bns_nv = nv.cycle_mean("BNS")
    at = dict(zip(c.phases(), c.series("BNS")))
    if 0.25 in at and 0.75 in at:
        lo, hi = rigid_bed_scaling(gamma, float(a))
        q1, q3 = ratio(at[0.25], bns_nv), ratio(at[0.75], bns_nv)
        rep.add(a, f"f = {f:g}: stresses scale with the phase (0.5x at T/4, 1.5x at 3T/4)",
                f"BNS/BNS_NV: T/4 {q1}, 3T/4 {q3}",
                f"within 0.15 of a rigid bed's {lo:.3f} and {hi:.3f} (1 -+ Gamma / cos theta)",
                both(near(q1, lo, 0.15), near(q3, hi, 0.15)))


def findings_24(rep, nv, cases, gamma):
    """24 degrees: steady inertial flow, little changed except by slow vibration."""
    if not nv.present:
        rep.missing("24", "NV inertial flow", nv.path)
        return
    nv_24(rep, nv)
    for f, c in sorted(cases.items()):
        if c.present:
            case_24(rep, f, c, nv)
        else:
            case_missing(rep, "24", f, c)
    effect_by_frequency_24(rep, nv, cases)


def case_missing(rep, a, f, c):
    """The row of a case whose outputs are not there, saying how far it got (running,
    given up, finished but not post-processed, or not run: stage_report.not_finished)."""
    rep.add(a, f"f = {f:g}", f"{not_finished(c.path)}: {c.path}", "", None)


def effect_by_frequency_24(rep, nv, cases):
    """The study's section 5 (and abstract: mobility "enhanced by low-frequency vibration")
    at 24 degrees, as the 19 degree "faster as f falls" is at 19: our reading that the
    cycle-mean surface velocity over NV's falls by more than 2 SE from each of f = 0.1,
    0.2, 1 to the next (section 4.1 itself says only that f = 0.2 and 0.1 change the
    mobility; f = 1 and 10 both change little: their order is not a statement). Decided
    while a case is missing only by present cases that break it."""
    name = "the vibration's effect grows as f falls (f = 0.1, 0.2, 1)"
    u_nv = nv.cycle_mean("u_surface")
    wanted = [f for f in sorted(cases) if f <= 1]
    speeds = {f: cases[f].cycle_mean("u_surface") for f in wanted if cases[f].present}
    gains = {f: ratio(u, u_nv) for f, u in speeds.items()}
    gaps = [f for f in wanted if f not in gains]
    if len(gains) < 2:
        rep.missing("24", name, "two or more of the cases at f = 0.1, 0.2, 1")
        return
    low = sorted(gains)
    # each step over the one NV value: its error scales both sides alike, not their order
    steps = [((speeds[lo].v - speeds[hi].v) / u_nv.v, math.hypot(speeds[lo].se, speeds[hi].se) / u_nv.v)
             for lo, hi in zip(low, low[1:])]
    verdict = exceeds(steps)
    pending = f"; not measured yet: {', '.join(f'f={f:g}' for f in gaps)}" if gaps else ""
    rep.add("24", name, "cycle-mean u_surface / NV: " + ", ".join(f"f={f:g}: {gains[f]}" for f in low) + pending,
            "falls by more than 2 SE from each f to the next higher one (our reading of the study's section 5; "
            "at 19 degrees: faster as f falls)", None if gaps and verdict is not False else verdict)


def nv_24(rep, nv):
    """The NV control: steady (a precondition), Bagnold profile, bulk phi, the inertial branch."""
    a = "24"
    steady_nv(rep, a, nv)
    expo, h, r2 = bagnold_fit(nv)
    rep.add(a, "NV: Bagnold profile u_x ~ H^3/2 - (H - z)^3/2",
            f"fitted exponent {expo:.3g} (H = {h:.3g} d, R^2 {r2:.4f})", "exponent within 0.2 of 1.5, R^2 > 0.98",
            abs(expo - 1.5) < 0.2 and r2 > 0.98)
    bvf_nv = nv.cycle_mean("BVF")
    rep.add(a, "NV: bulk volume fraction about 0.57", f"BVF = {bvf_nv}", "within 0.01 of 0.57",
            near(bvf_nv, 0.57, 0.01))
    if nv.flowcurve is not None:
        fc = nv.flowcurve
        source = fc.get("master", {}).get("constants_source", "?")
        name = "NV: data on the inertial branch of the flow curve"
        ib = fc.get("inertial_branch")
        if ib is None or ib.get("rms_log_misfit") is None:  # null: no usable bin (JSON has no inf)
            rep.missing(a, name, "flowcurve.json's inertial_branch (rerun chutepost flowcurve)")
        else:
            share = ib["points_below_phi_c"] / ib["usable_points"] if ib["usable_points"] else 0.0
            rep.add(a, name, f"rms log misfit to P* = b^2 g*^2: {ib['rms_log_misfit']:.3g} over "
                    f"{ib['points_below_phi_c']} of {ib['usable_points']} usable bins (below phi_c "
                    f"{fc['phi_c_used']:g}, {source})",
                    f"at least 3/4 of the usable bins below phi_c, rms log misfit < {ON_CURVE_LOG:g} (a factor 1.5)",
                    share >= 0.75 and ib["rms_log_misfit"] < ON_CURVE_LOG)


def steady_nv(rep, a, nv):
    """The NV control is steady over its NV window (workflow/flow_check.py): the study's
    NV findings are about a steady flow."""
    name = "NV control steady over its sample window (precondition)"
    fc = nv.flow_check
    if fc is None:
        rep.missing(a, name, os.path.join(nv.path, "flow-check.json"))
        return
    th = fc["thermo"]
    series = {name: nv_drift(th[name]) for name in ("u_x", "ke")}
    dumps = bool(fc["dumps"]["steady"])
    # judged here by the rule the criterion states, not taken from the file (an older
    # flow check decided by an older rule)
    steady = dumps and all(ok for _, ok in series.values())
    older = ("" if steady == bool(fc["steady"]) else
             f"; the flow-check file says {'steady' if fc['steady'] else 'not steady'} (an earlier rule)")
    measured = (f"drift over {fc['window'][1] - fc['window'][0]:g} t0: u_x {series['u_x'][0]}, KE {series['ke'][0]}; "
                f"NV dumps {'steady' if dumps else 'not steady'}{older}")
    criterion = (f"each drift below {th['u_x']['tolerance']:.1%} (u_x), {th['ke']['tolerance']:.1%} (KE) "
                 "with its SE below the same, or at rest; chutepost steady on the dumps")
    rep.add(a, name, measured, criterion, steady)


def nv_drift(t):
    """A flow check's thermo series: ("+0.18% +/- >=0.19% (+0.9 SE)", whether it passes the
    rule: at rest, or its drift below the tolerance with an SE at most the tolerance). An
    older flow-check.json has no relative_drift_se: its slope's drift over its
    significance; an SE without a blocking plateau is a lower bound (>=)."""
    se = t.get("relative_drift_se")
    if se is None and t.get("slope_over_se"):
        se = abs(t["relative_drift"] / t["slope_over_se"])
    bound = ">=" if t.get("se_plateau") is False else ""
    text = (f"{t['relative_drift']:+.2%}" + (f" +/- {bound}{se:.2%}" if se is not None else "")
            + f" ({t['slope_over_se']:+.1f} SE)")
    tol = t["tolerance"]
    ok = bool(t.get("static")) or (abs(t["relative_drift"]) < tol and se is not None and se <= tol)
    return text, ok


# The study's "free surface velocity increased by up to 15 %" (its section 4.3, Fig. 9a:
# the profiles at the phases against NV) read as the highest phase's rise, 15 % within
# a third of itself.
SURFACE_RISE, SURFACE_RISE_TOL = 0.15, 0.05
# A phase lag counts once it is beyond the tolerance "near 3T/4" allows the BVF peak.
PHASE_TOL = 0.125


def case_24(rep, f, c, nv):
    """One vibrated case at 24 degrees against its NV control. The study states the rise
    of the surface velocity, the bed's compression, its binary collisions and the
    out-of-phase stresses for slow vibration (f = 0.1; SPEC 8: f <= 0.2), and that f = 1
    and 10 change little: only those are tested at each f."""
    a = "24"
    u_nv, bvf_nv = nv.cycle_mean("u_surface"), nv.cycle_mean("BVF")
    gain = ratio(c.cycle_mean("u_surface"), u_nv)
    if f > 0.2:
        rep.add(a, f"f = {f:g}: surface velocity changes little", f"cycle-mean u_surface / NV = {gain}",
                "within 0.05 of 1", near(gain, 1.0, 0.05))
        return
    surface_rise(rep, a, f, c, u_nv, gain)
    compression(rep, a, f, c, bvf_nv)
    if c.network is None:
        rep.missing(a, f"f = {f:g}: binary collisions dominate", os.path.join(c.path, "network.csv"))
    else:
        binary = [value_of(r, "binary_fraction") for r in c.network]
        top, highest, dominate = at_some_phase(binary, lambda x: x.v > 0.5)
        low = min(range(len(binary)), key=lambda k: binary[k].v)
        rep.add(a, f"f = {f:g}: binary collisions dominate",
                f"binary fraction of contacts: cycle mean {mean_of_correlated(binary)}, "
                f"highest {binary[top]} at phase {c.network[top]['phase']:g} "
                f"({less_picking(binary[top].v, highest, len(binary))}), "
                f"lowest {binary[low]} at phase {c.network[low]['phase']:g}",
                "the highest phase's binary fraction, less the bias of picking it, > 0.5: most contacts "
                "isolated pairs (our reading of the study's \"dominated by binary collisions\", which it "
                "shows in pictures of the network, binary bonds \"clearly visible especially at T/4 and "
                "T/2\"; above 0.5 as measured only: undecided)", dominate)
    out_of_phase(rep, a, f, c, nv)
    off_master_curve(rep, a, f, c, nv)


# A flow-curve bin within this log-distance of a curve is on it: a factor 1.5, the bound
# of the 24 degree NV "on the inertial branch" finding
ON_CURVE_LOG = 0.4
# SPEC.md 7: phi_c's sensitivity is asked at +/- this
PHI_C_SENSITIVITY = 0.005


def usable_number(x):
    return isinstance(x, float) and math.isfinite(x) and x > 0


def master_branches(fc, g):
    """The master curves at g* with the constants chutepost scaled by (flowcurve.json:
    b_used, a_QS, a_int): (the inertial one, below phi_c; the quasi-static one, above),
    SPEC.md 7 (vibrochute.master_law)."""
    b, a_qs, a_int = fc["b_used"], fc["master"]["a_QS"], fc["master"]["a_int"]
    return master_law.inertial(g, a_int, b), master_law.quasi_static(g, a_qs, a_int)


def star(phi, p_hat, g_hat, phi_c):
    """(P*, g*) of a bin scaled at phi_c (SPEC.md 7), None at phi = phi_c: the one place
    the findings rescale chutepost's P^ and g^ (to ask what phi_c +/- 0.005 would say)."""
    return None if phi == phi_c else master_law.scaled(phi, p_hat, g_hat, phi_c)


def share_between(fc, bins, phi_c):
    """The sides of (phi, P^, g^) bins scaled at phi_c: between the curves (more than
    ON_CURVE_LOG from both), on or below the inertial one, on or above the quasi-static
    one, and "closed" where the curves are within 2 ON_CURVE_LOG of each other (large g*,
    where they converge: between cannot be told there); and the count of the others."""
    sides = {"between": 0, "below": 0, "above": 0, "closed": 0}
    n = 0
    for phi, p_hat, g_hat in bins:
        scaled = star(phi, p_hat, g_hat, phi_c)
        if scaled is None:
            continue
        p, g = scaled
        lo, hi = master_branches(fc, g)
        if math.log(hi / lo) <= 2 * ON_CURVE_LOG:
            sides["closed"] += 1
            continue
        n += 1
        if math.log(p / lo) <= ON_CURVE_LOG:
            sides["below"] += 1
        elif math.log(hi / p) <= ON_CURVE_LOG:
            sides["above"] += 1
        else:
            sides["between"] += 1
    return sides, n


def between_master_curves(rep, a, f, c):
    """The study's Fig. 8 at 19 degrees (its text, not SPEC.md 8): the phases' P*-g* data
    fall between the quasi-static and the inertial master curves, off steady simple shear.
    A bin is between when its P* is more than a factor 1.5 (ON_CURVE_LOG) above the
    inertial curve and below the quasi-static one at its g*; data on a curve are not. The
    verdict at chutepost's phi_c is undecided when phi_c +/- 0.005 (SPEC.md 7's
    sensitivity) gives the other one: bins near phi_c scale by large factors."""
    name = f"f = {f:g}: flow-curve data between the quasi-static and inertial master curves"
    rows = read_rows(os.path.join(c.path, "flowcurve.csv"))
    fc = c.flowcurve
    if fc is None or rows is None or "flag" not in (rows[0] if rows else {}):
        rep.missing(a, name, os.path.join(c.path, "flowcurve.csv (with its flag column) and flowcurve.json"))
        return
    bins = [(r["phi"], r["P_hat"], r["g_hat"]) for r in rows
            if r["flag"] in ("", None) and usable_number(r["phi"]) and usable_number(r["P_hat"])
            and usable_number(r["g_hat"])]
    phi_c = fc["phi_c_used"]
    shares = {}
    for dp in (0.0, -PHI_C_SENSITIVITY, PHI_C_SENSITIVITY):
        sides, n = share_between(fc, bins, phi_c + dp)
        shares[dp] = (sides, n)
    sides, n = shares[0.0]
    if n == 0:
        rep.add(a, name, "no usable flow-curve bin", "", None)
        return
    holds = [s["between"] >= 0.75 * m for s, m in shares.values() if m]
    verdict = holds[0] if all(h == holds[0] for h in holds) else WITHIN_SE
    rep.add(a, name, f"{sides['between']} of {n} usable bins (all phases and depths) between, {sides['below']} on or "
            f"below the inertial curve, {sides['above']} on or above the quasi-static one, {sides['closed']} more "
            f"where the curves are within a factor 1.5^2 (phi_c {phi_c:.3g}); "
            + ", ".join(f"{shares[dp][0]['between'] / shares[dp][1]:.0%} at phi_c {phi_c + dp:.3g}"
                        for dp in (-PHI_C_SENSITIVITY, PHI_C_SENSITIVITY) if shares[dp][1])
            + f" ({fc['master'].get('constants_source', '?')})",
            "at least 3/4 of the usable bins, pooled, where the curves are more than a factor 1.5^2 apart, "
            "between them by more than a factor 1.5 from each; the verdict at phi_c +/- 0.005 different: "
            "undecided", verdict)


def usable_bins(rows):
    """(phase, z_mid, phi, P^, g^) of a flowcurve.csv's usable bins (no flag), or None
    when it has no flag column (it could not tell the base and surface bins)."""
    if not rows or "flag" not in rows[0]:
        return None
    return [(r["phase"], r["z_mid"], r["phi"], r["P_hat"], r["g_hat"]) for r in rows
            if r["flag"] in ("", None) and all(usable_number(r[k]) for k in ("phi", "P_hat", "g_hat"))]


def log_residual(fc, phi, p_hat, g_hat, phi_c):
    """log(P* / master curve) of a bin scaled at phi_c, against its own branch (phi below
    or above phi_c, as chutepost's collapse_misfit); None at phi = phi_c."""
    scaled = star(phi, p_hat, g_hat, phi_c)
    if scaled is None:
        return None
    lo, hi = master_branches(fc, scaled[1])
    return math.log(scaled[0] / (lo if phi < phi_c else hi))


# A phase's offset from NV's needs at least this many depth bins paired with NV's
MIN_PAIRED_BINS = 3


def paired_offsets(fc, bins, nv_bins, phi_c):
    """Per phase of the case, the mean over depth of its bins' log residual minus the NV
    data's at the same depth (NV pooled over its phases; the depth profile both share
    cancels), with the SE of that mean from the differences' scatter: {phase: Value};
    phases with fewer than MIN_PAIRED_BINS pairs are left out."""
    nv = {}
    for _, z, phi, p, g in nv_bins:
        r = log_residual(fc, phi, p, g, phi_c)
        if r is not None:
            nv.setdefault(z, []).append(r)
    nv = {z: sum(rs) / len(rs) for z, rs in nv.items()}
    diffs = {}
    for phase, z, phi, p, g in bins:
        r = log_residual(fc, phi, p, g, phi_c)
        if r is not None and z in nv:
            diffs.setdefault(phase, []).append(r - nv[z])
    out = {}
    for phase, d in sorted(diffs.items()):
        if len(d) >= MIN_PAIRED_BINS:
            mean = sum(d) / len(d)
            sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (len(d) - 1))
            out[phase] = Value(mean, sd / math.sqrt(len(d)))
    return out


def off_master_curve(rep, a, f, c, nv):
    """The study's Fig. 8 at 24 degrees (its text, not SPEC.md 8): the vibrated data
    deviate from the master curve the NV data follow. Deviating: at some phase the data's
    log offset from the curve, depth by depth against the NV data's at the same depth,
    averages more than a factor 1.5 (ON_CURVE_LOG); short of it by less than 2 SE, or a
    verdict that phi_c +/- 0.005 turns: undecided. The farthest phase is taken less the
    bias of picking it (casedata.highest_of)."""
    name = f"f = {f:g}: flow-curve data deviate from the master curve"
    bins, nv_bins = (usable_bins(read_rows(os.path.join(x.path, "flowcurve.csv"))) for x in (c, nv))
    if c.flowcurve is None or None in (bins, nv_bins):
        rep.missing(a, name, "flowcurve.csv (with its flag column) and flowcurve.json of the case and its NV control")
        return
    phi_c = c.flowcurve["phi_c_used"]
    verdicts, text = [], ""
    for dp in (0.0, -PHI_C_SENSITIVITY, PHI_C_SENSITIVITY):
        shifts = paired_offsets(c.flowcurve, bins, nv_bins, phi_c + dp)
        if not shifts:
            verdicts.append(None)
            continue
        phases = sorted(shifts)
        k, farthest, at_dp = at_some_phase([Value(abs(shifts[p].v), shifts[p].se, shifts[p].lower_bound)
                                              for p in phases], lambda x: beyond(x.v, x.se, ON_CURVE_LOG))
        far = phases[k]
        verdicts.append(at_dp)
        if dp == 0.0:
            text = (f"log offset from the master curve against NV's at the same depth, per phase "
                    f"{min(v.v for v in shifts.values()):+.3g} to {max(v.v for v in shifts.values()):+.3g}; "
                    f"farthest at phase {far:g}: {shifts[far]:+.3g}, |offset| "
                    f"{less_picking(abs(shifts[far].v), farthest, len(phases))} (phi_c {phi_c:.3g})")
        else:
            text += (f"; at phi_c {phi_c + dp:.3g}: farthest at phase {far:g}, {shifts[far]:+.3g}, "
                     f"bias-corrected {farthest.v:.3g}")
    if verdicts[0] is None:
        rep.add(a, name, f"no phase with {MIN_PAIRED_BINS} usable bins paired with the NV data's", "", None)
        return
    verdict = verdicts[0] if all(v == verdicts[0] for v in verdicts) else WITHIN_SE
    rep.add(a, name, text,
            f"at some phase the depth-paired offset, less the bias of picking the farthest, beyond {ON_CURVE_LOG:g} "
            "(a factor 1.5, the bound of the NV data on the inertial branch); short by less than 2 SE, or turned by phi_c +/- 0.005: undecided", verdict)


def less_picking(raw, corrected, n):
    """A highest-of-n value before (raw, a number) and after highest_of, as the report
    writes it: the corrected value and what was taken off (the bias in its own SE)."""
    bias = selection_bias(n)
    own = (raw - corrected.v) / bias if bias > 0 else 0.0
    return f"bias-corrected {corrected.v:.4g}: the highest of {n} less {bias:.2f} x its own SE {own:.2g}"


def above_band(top):
    """What the rise's verdict cannot say: a highest phase above the study's band as measured."""
    return (f" (above the study's band as measured: a rise larger than its up to {SURFACE_RISE:.0%})"
            if top.v - 1 > SURFACE_RISE + SURFACE_RISE_TOL else "")


def beyond(x, se, bound):
    """x > bound: True; short of it by less than 2 SE: WITHIN_SE (undecided); else False."""
    if x > bound:
        return True
    return WITHIN_SE if math.isfinite(se) and x + 2 * se > bound else False


def unresolved(c, name):
    """The 'measured' text of a phase finding that cannot be judged."""
    return f"{name}: {unresolved_text(c.series(name))}"


def compression(rep, a, f, c, bvf_nv):
    """The study: the bed compresses (T/2 - 3T/4) and dilates within a cycle, its bulk
    phi lower than NV's except at the peak around 3T/4: where the peak is, and (the
    abstract's mechanism: vibration lowers the solid fraction) whether phi is below NV
    away from whichever peak it has (at every phase when it has none)."""
    # the abstract's "reduction in the solid volume fraction": over the cycle
    mean = c.cycle_mean("BVF")
    gap, gap_se = bvf_nv.v - mean.v, math.hypot(mean.se, bvf_nv.se)
    rep.add(a, f"f = {f:g}: phi lower than NV over the cycle",
            f"cycle mean {mean}, NV {bvf_nv}: below by {in_se(gap, gap_se, mean.lower_bound or bvf_nv.lower_bound)} SE",
            "cycle-mean BVF below NV by more than 2 SE (below by less: undecided)", exceeds([(gap, gap_se)]))
    bvf = c.series("BVF")
    peak_name, lower_name = (f"f = {f:g}: the bed compresses and dilates, phi peaks near 3T/4",
                             f"f = {f:g}: phi lower than NV except at its peak")
    if not phase_resolved(bvf):
        for name in (peak_name, lower_name):
            rep.add(a, name, unresolved(c, "BVF"), "", None)
        return
    ok, text = extreme_near(bvf, c.phases(), 0.75, PHASE_TOL)
    rep.add(a, peak_name, f"BVF {text}",
            "significant oscillation (fundamental > 3 SE) highest within 1/8 of 0.75 (the parabola's "
            "vertex through the highest bin)", ok)
    R, R_se, _, _ = fundamental(bvf, c.phases())
    peaked = R > 3 * R_se
    # "at its peak": within 1/8 cycle of where phi is highest (the vertex, not the highest
    # bin: a bin 0.15 from a peak between two bins is away from it; a bin exactly 1/8 from
    # a vertex on a bin is near)
    top = peak_of(bvf, c.phases())[0]
    others = [v for p, v in zip(c.phases(), bvf) if not peaked or phase_distance(p, top) > PHASE_TOL + 1e-9]
    gaps = [(bvf_nv.v - v.v, math.hypot(v.se, bvf_nv.se), v.lower_bound or bvf_nv.lower_bound) for v in others]
    where = f"more than 1/8 from the peak ({top:.3g})" if peaked else "at every phase (no significant peak)"
    least = min(gaps, key=lambda g: g[0] / g[1] if g[1] > 0 else (math.inf if g[0] > 0 else -math.inf))
    gaps = [g[:2] for g in gaps]
    rep.add(a, lower_name,
            f"cycle mean {c.cycle_mean('BVF')}, NV {bvf_nv}; {where} at most {max(v.v for v in others):.4g}, "
            f"the least below NV by {in_se(*least)} SE",
            "BVF below NV by more than 2 SE at every phase more than 1/8 from the peak (at every "
            "phase without a significant oscillation); below, but not all by 2 SE: undecided", exceeds(gaps))


def surface_rise(rep, a, f, c, u_nv, gain):
    """The study's "increased by up to 15 %" of a bed vibration makes more mobile: the
    highest phase bin's surface velocity over NV's rises by about 15 % and the cycle mean
    is above NV's (a bed slower on average with one fast phase is not). The highest bin is
    taken less the bias of picking it (casedata.highest_of)."""
    name = f"f = {f:g}: surface velocity rises (by up to about 15 %)"
    per_phase = [ratio(c.widened(v), u_nv) for v in c.series("u_surface")]
    if not all(math.isfinite(g.se) for g in per_phase + [gain]):
        rep.add(a, name, unresolved(c, "u_surface"), "", None)
        return
    own = [v.se / u_nv.v for v in c.series("u_surface")]  # the blocks' error, not the shared ones
    k, top, rises = highest_in_band(per_phase, 1 + SURFACE_RISE, SURFACE_RISE_TOL, own)
    faster = True if gain.v - 1 > 2 * gain.se else WITHIN_SE if gain.v - 1 >= -2 * gain.se else False
    rep.add(a, name, f"highest phase ({c.phases()[k]:g}): u_surface / NV = {per_phase[k]}, "
            f"{less_picking(per_phase[k].v, top, len(per_phase))}{above_band(per_phase[k])}; cycle mean {gain}",
            f"the highest phase's rise within {SURFACE_RISE_TOL:g} of {SURFACE_RISE:g} (the study: up to "
            "15 %), above the band's lower edge less the bias of picking it and below its upper edge as "
            "measured, and the cycle mean above NV by 2 SE (missed by less than 2 SE: undecided)",
            both(rises, faster))


def out_of_phase(rep, a, f, c, nv):
    """The bulk normal stress's fundamental lags or leads a bed moving with the base (peak
    at 3T/4) by more than the 1/8 cycle "near 3T/4" allows; a stress without a significant
    fundamental does not respond to the base at all, so not out of phase either. Then the
    study's "periodic but not sinusoidal" (its Fig. 11a inset): a harmonic above the first
    significant and a tenth of the fundamental at least."""
    bns = c.series("BNS")
    names = (f"f = {f:g}: stress response out of phase with the base",
             f"f = {f:g}: stress response periodic but not sinusoidal")
    if not phase_resolved(bns):
        for name in names:
            rep.add(a, name, unresolved(c, "BNS"), "", None)
        return
    R, R_se, peak, peak_se = fundamental(bns, c.phases())
    text = (f"BNS fundamental: amplitude {fitted(R, R_se, bns):.3g} m g / d^2 (NV BNS "
            f"{nv.cycle_mean('BNS')}), peak at phase {fitted(peak, peak_se, bns):.3g} (a bed moving "
            "with the base: 0.75)")
    if not R > 3 * R_se:
        verdict = False
        text += "; amplitude not significant"
    else:
        off = phase_distance(peak, 0.75)
        verdict = True if off > PHASE_TOL + 2 * peak_se else WITHIN_SE if off > PHASE_TOL - 2 * peak_se else False
    rep.add(a, names[0], text,
            f"significant fundamental (> 3 SE) whose peak is more than {PHASE_TOL:g} cycle from 0.75 "
            "(within 2 SE of that: undecided)", verdict)
    # harmonics 2 .. below Nyquist (n / 2 is not a sinusoid's amplitude this fit measures)
    upper = {k: fundamental(bns, c.phases(), k)[:2] for k in range(2, (len(bns) + 1) // 2)}
    if not upper:
        rep.add(a, names[1], f"{len(bns)} phase bins: no harmonic above the first below Nyquist", "", None)
        return
    z = amplitude_threshold(3.0, len(upper))  # any of several harmonics: each held to more than 3 SE
    passing = [k for k, (R_k, se_k) in upper.items() if R_k > z * se_k and R_k > 0.1 * R]
    k = passing[0] if passing else max(upper, key=lambda j: upper[j][0])
    rep.add(a, names[1], f"BNS harmonic {k}: amplitude {fitted(*upper[k], bns):.3g}, against the "
            f"fundamental's {R:.3g}",
            f"a harmonic above the first > {z:.3g} SE (3 SE for one look, Sidak over the {len(upper)} Rayleigh amplitudes "
            "below Nyquist) and > 0.1 x the fundamental", bool(passing))


def without_blocks_note(stages):
    if not stages:
        return ""
    return (" Stages without bulk-cycle.csv (post-processed before chutepost profiles wrote it, or "
            "their dumps pruned), whose cycle and depth means take the phases' and bins' errors "
            "combined (as moving together, an upper bound; a velocity's phases as independent): "
            + ", ".join(stages) + ".")


def write_report(rep, scene_dir, command, errors_note):
    md = ["# The study's findings against this sweep (generated by workflow/findings.py)", "",
          f"Command: `{command}`.", "",
          "Numbers are block averages of chutepost with their standard errors; the criteria "
          "turn the study's statements (SPEC.md 8) into tests. " + errors_note + " " + LOWER_BOUND_NOTE
          + without_blocks_note(rep.without_blocks), "",
          "| angle | finding | measured | criterion | verdict |", "|---|---|---|---|---|"]
    md += ["| " + " | ".join(cell(x) for x in row) + " |" for row in rep.rows]
    counts = {v: sum(r[4] == v for r in rep.rows) for v in VERDICTS}
    md += ["", ", ".join(f"{n} {v}" for v, n in counts.items()) + "."]
    write_atomic(os.path.join(scene_dir, "findings.md"), "\n".join(md) + "\n")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["angle", "finding", "measured", "criterion", "verdict"])
    w.writerows(rep.rows)
    write_atomic(os.path.join(scene_dir, "findings.csv"), buf.getvalue())
    return counts


def write_replicas(reports, path, command):
    """One row per finding, the verdict and measured numbers of every replica side by side."""
    names = [os.path.basename(os.path.normpath(d)) for d, _ in reports]
    keys = []
    for _, rep in reports:
        keys += [(r[0], r[1]) for r in rep.rows if (r[0], r[1]) not in keys]
    md = ["# The study's findings over independent replicas (generated by workflow/findings.py)", "",
          f"Command: `{command}`.", "",
          "Each replica is the same scene from another random packing of base and bed (SEED); "
          "a finding that holds in every replica does not hang on one packing.", "",
          "| angle | finding | " + " | ".join(names) + " | consistent in |",
          "|---|---|" + "---|" * len(names) + "---|"]
    for key in keys:
        cells, hits = [], 0
        for _, rep in reports:
            row = next((r for r in rep.rows if (r[0], r[1]) == key), None)
            cells.append(cell(f"{row[4]}: {row[2]}") if row else "not measured")
            hits += bool(row and row[4] == "consistent")
        md.append(f"| {key[0]} | {cell(key[1])} | " + " | ".join(cells) + f" | {hits} of {len(reports)} |")
    write_atomic(path, "\n".join(md) + "\n")


def findings_of(scene_dir, a, scatter):
    rep = Report()
    for theta in a.thetas.split():
        nv = Run(flow_dir(scene_dir, theta), scatter)
        cases = {float(f): Run(case_dir(scene_dir, theta, f, a.gamma, a.nphase), scatter)
                 for f in a.freqs.split()}
        rep.without_blocks += [os.path.relpath(r.path, scene_dir) for r in (nv, *cases.values())
                               if r.present and r.cycle is None]
        check = {19.0: findings_19, 24.0: findings_24}.get(float(theta))
        if check is None:
            rep.add(theta, "(the study reports findings at 19 and 24 degrees only)", "", "", None)
        else:
            check(rep, nv, cases, float(a.gamma))
    return rep
