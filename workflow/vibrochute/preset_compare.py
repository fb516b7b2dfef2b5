"""The accuracy presets against the reference on the cases a campaign ran: for each preset
and case (angle, f; f = 0 is the NV control), the surface velocity, mean velocity, BVF,
the vibration effects (cycle-mean u_surface over the NV control's, minus 1; cycle-mean
BVF minus the NV control's: the dilation), the u_x and
sigma_zz profile differences, each against the reference preset's same case with the
combined standard error, the sound-crossing time over the period (the rule for a
softened preset at high frequency), and the case's atom-steps and wall time. Reads
RUNS/<scene>-<mode>[-<preset>]/ only (workflow/preset_table.py, make reproduction)."""
import math
import os

from .layout import case_dir, flow_dir, scene_dir
from .profiles import mean_ux, phase_rows, profile_difference, read_csv, scalar_difference
from .stage_report import early_sample, not_finished, sampled_window, stage_summary
from . import common_window, preset_rule
from .casedata import LOWER_BOUND_NOTE, STATIC_SPEED, Run, Value, mean_of, value_of
from .window_scatter import choose, note, sample_window


def stage_of(a, preset, theta, freq):
    d = scene_dir(a.runs, a.scene, a.mode, preset)
    if float(freq) == 0:
        return flow_dir(d, theta)
    return case_dir(d, theta, freq, a.gamma, a.nphase)


def measures(a, preset, theta, freq, scatter=None):
    """The numbers of one case of one preset, or None when it has not been run; the
    velocities' SEs widened by the window-to-window scatter (None: blocks only)."""
    d = stage_of(a, preset, theta, freq)
    summary = stage_summary(d)
    if summary is None or not os.path.exists(os.path.join(d, "bulk.csv")):
        return None
    # cycle means over the phase bins (an NV flow has one): every phase weighs the same,
    # as in the vibration effect; the surface height (for the sound rule) at phase 0
    run = Run(d, scatter)
    rows = read_csv(os.path.join(d, "profiles.csv"))
    u_surface, bvf = run.cycle_mean("u_surface"), run.cycle_mean("BVF")
    if run.cycle is not None and "u_mean" in run.cycle:
        u_mean = run.cycle_mean("u_mean")  # its error from the cycles, widened
    else:  # older outputs: the phases' profile means, as independent, widened
        u_mean = run.widened(mean_of([Value(*mean_ux(phase_rows(rows, k))) for k in range(len(run.bulk))]))
    out = {"dir": d, "rows": rows, "phase_bins": len(run.bulk),
           "relative_scatter": run.scatter.relative_for(sample_window(d)) if run.scatter else 0.0,
           "u_surface": (u_surface.v, u_surface.se), "surface": run.bulk[0]["surface"], "meta": summary["meta"],
           "u_mean": (u_mean.v, u_mean.se), "bvf": (bvf.v, bvf.se),
           "wall_s": summary["wall_s"], "atom_steps": summary["atom_steps"],
           "t0_integrated": summary["t0_integrated"],
           "steady": summary["steady"], "window": sampled_window(d, summary["meta"]),
           # the numbers whose SE is a lower bound (no blocking plateau: casedata.Value)
           "lower_bound": {k for k, x in (("u_surface", u_surface), ("u_mean", u_mean), ("bvf", bvf))
                           if x.lower_bound}}
    if float(freq) > 0:
        nv = stage_of(a, preset, theta, 0)
        nv_run, nv_summary = Run(nv, scatter), stage_summary(nv)
        nv0 = nv_run.bulk[0] if nv_run.bulk else None
        if nv0 is not None and nv_summary is not None:
            # the dilation: a static bed has one too
            b_nv = nv_run.cycle_mean("BVF")
            out["bvf_effect"] = (bvf.v - b_nv.v, math.hypot(bvf.se, b_nv.se))
            if bvf.lower_bound or b_nv.lower_bound:
                out["lower_bound"].add("bvf_effect")
        # a velocity effect only over a flowing NV control (a static one has none)
        if nv0 is not None and nv_summary is not None and abs(nv0["u_surface"]) >= STATIC_SPEED:
            v, sv = u_surface.v, u_surface.se
            nv_surface = nv_run.widened(value_of(nv0, "u_surface"))
            u, su = nv_surface.v, nv_surface.se
            out["effect"] = (v / u - 1, math.hypot(sv / u, v * su / u ** 2))
            if u_surface.lower_bound or nv_surface.lower_bound:
                out["lower_bound"].add("effect")
    return out


def phase_aligned(m, ref):
    """The two cases' profile rows paired phase bin by phase bin and depth bin by depth
    bin (every phase of the cycle: profile differences are rms over phases and depths)."""
    mine, theirs = [], []
    for k in range(min(m["phase_bins"], ref["phase_bins"])):
        a, b = phase_rows(m["rows"], k), phase_rows(ref["rows"], k)
        mine += a[:len(b)]
        theirs += b[:len(a)]
    return mine, theirs


def bound_of(m, ref, key):
    """'>=' where either case's SE of `key` is a lower bound (LOWER_BOUND_NOTE)."""
    return ">=" if key in m["lower_bound"] or key in ref["lower_bound"] else ""


def fmt(rel_z, bound=""):
    """'+1.23 % (+0.4 SE)'; with a lower-bound SE the SE count is an upper bound:
    '+1.23 % (at most 0.4 SE)' (no '|' in a table cell)."""
    rel, z = rel_z
    if not math.isfinite(z):
        return f"{100 * rel:+.2f} % (n/a SE)"
    return f"{100 * rel:+.2f} % (at most {abs(z):.1f} SE)" if bound else f"{100 * rel:+.2f} % ({z:+.1f} SE)"


# Two beds at rest: every frame samples the same frozen packing, so an SE from the frames
# is about 0 and says nothing of how another packing would differ; no SE count is shown
AT_REST_SE = "(beds at rest: no sampling error)"


def both_at_rest(m, ref, key):
    """Both velocities below the static speed: a relative difference of two numbers near 0
    is noise over noise (thousands of per cent), so such a pair is shown as it is."""
    return abs(m[key][0]) < STATIC_SPEED and abs(ref[key][0]) < STATIC_SPEED


def scalar_cell(m, ref, key):
    """The cell of u_surface, u_mean or BVF: the difference with its SE count, or both
    velocities where both beds are at rest."""
    if key != "bvf" and both_at_rest(m, ref, key):
        return f"both at rest: {m[key][0]:.2g} / {ref[key][0]:.2g} (g d)^1/2"
    if both_at_rest(m, ref, "u_surface"):  # a frozen bed's samples are one state: SE about 0
        return f"{100 * scalar_difference(m[key], ref[key])[0]:+.2f} % {AT_REST_SE}"
    return fmt(scalar_difference(m[key], ref[key]), bound_of(m, ref, key))


def effect_cell(m, key, scale, digits):
    """'e +/- se' of an effect, '+/- >=se' where its SE is a lower bound."""
    e, se = m[key]
    return f"{scale * e:+.{digits}f} +/- {'>=' if key in m['lower_bound'] else ''}{scale * se:.{digits}f}"


# A preset agrees with the reference when each headline number (u_surface, u_mean, BVF,
# the vibration effects) is within AGREE of it or within 2 combined SE (the reproduction's
# target, issue "The study reproduced at its own scale"). An effect is held to AGREE of
# the reference's effect itself, not of the quantity it changes: BVF's 3 % is 0.017, more
# than the 24 degree dilation of about 0.012, so a preset could lose the dilation and
# still agree in BVF; likewise 3 percentage points of u_surface against a rise of 19 %.
# Where the reference's effect is about 0 (f = 1, 10 at 24 degrees) its 3 % is about 0
# too and the 2 SE clause decides. Two static beds agree in their velocities. Whether a
# preset is expected to agree is the rule, vibrochute.preset_rule.
AGREE = 0.03
EFFECTS = (("effect", "u_surface effect"), ("bvf_effect", "BVF change"))


def agreement(m, ref):
    """(agrees, the quantities that do not). A value or SE that is not a number agrees
    with nothing and widens nothing."""
    off = []
    for name in ("u_surface", "u_mean", "bvf"):
        if name != "bvf" and both_at_rest(m, ref, name):
            continue
        rel, z = scalar_difference(m[name], ref[name])
        if not abs(rel) <= AGREE and not abs(z) <= 2:
            off.append(name)
    for key, label in EFFECTS:
        # a velocity effect on one side only is a difference (one NV control static, the
        # other flowing); a dilation is compared only where both NV controls were run
        if (key in m or key in ref) if key == "effect" else (key in m and key in ref):
            (e, se), (r, sr) = m.get(key, (math.nan, 0)), ref.get(key, (math.nan, 0))
            if not abs(e - r) <= AGREE * abs(r) and not abs(e - r) <= 2 * math.hypot(se, sr):
                off.append(label)
    return not off, off


def soft_note(m, ref, label):
    """A quantity that differs, marked where its SE (either side's) is a lower bound: by 2
    SE it may still be within the error its blocks did not resolve."""
    key = dict((lab, k) for k, lab in EFFECTS).get(label, label)
    bound = key in m.get("lower_bound", ()) or key in ref.get("lower_bound", ())
    return f"{label} (on a lower-bound SE)" if bound else label


def rule_cells(preset, m, ref, freq):
    """Markdown cells: the rule's verdict and the measurement's (NV: no rule)."""
    valid = preset_rule.valid(preset, ref, freq, m)[0]
    agrees, off = agreement(m, ref)
    measured = "agrees" if agrees else "differs: " + ", ".join(soft_note(m, ref, label) for label in off)
    if valid is None:
        return f"n/a (NV) | {measured}"
    check = "confirmed" if valid == agrees else "CONTRADICTED"
    return f"{'valid' if valid else 'not valid'} | {measured} ({check})"


def unsteady(m, ref):
    """A comparison of runs that are not both steady says so (a preset's flow that runs
    away is compared over its last window, not at a steady state)."""
    notes = [f"{who}: {x['steady']}" for who, x in (("preset", m), ("reference", ref))
             if x["steady"].lower().startswith("not steady")]  # found not steady, not just unchecked
    # judged again after its dumps were gone (rejudge_steady.py), a case's profiles may
    # average from before its steady start: a window the test in force does not pass
    for who, x in (("preset", m), ("reference", ref)):
        early = early_sample(x["dir"])
        if early:
            shift = f", the mean u_surface from the steady start {early['shift']:+.2%}" if early["shift"] is not None else ""
            notes.append(f"{who}: sampled from {early['first']:.4g} t0, {early['early']:.4g} t0 before its steady "
                         f"start{shift}")
    return f"; {', '.join(notes)}" if notes else ""


def window_cell(m):
    """The t0 a case's profiles averaged, from the start of its stage ("?" where its
    profiles do not say): two cases sampled at different times after their starts may
    differ by what still changes slowly (a creeping or compacting bed)."""
    w = m.get("window")
    return f"{w[0]:.4g}-{w[1]:.4g}" if w else "?"


def common_cell(m, ref, freq, scatter):
    """u_surface of the two vibrated cases over the t0 both sampled (vibrochute.common_window)."""
    if float(freq) == 0:
        return "n/a (NV)"
    if both_at_rest(m, ref, "u_surface"):
        return "both at rest"
    try:
        window, mine, theirs = common_window.compare(m["dir"], ref["dir"], scatter)
    except (common_window.NoComparison, ValueError) as why:  # a file it cannot read is named; the table stands
        return f"n/a: {why}"
    bound = ">=" if mine.lower_bound or theirs.lower_bound else ""
    return f"{window[0]:.4g}-{window[1]:.4g} t0: " + fmt(scalar_difference((mine.v, mine.se), (theirs.v, theirs.se)), bound)


def per_t0(m, ref, cost):
    """A preset's cost per t0 integrated (every step its runs took, replays after an
    interruption included) over the reference's: the two stages of a case need not run
    equally long (a shorter transient, another start); "n/a" without a record of steps."""
    if not (m["t0_integrated"] and ref["t0_integrated"] and ref[cost]):
        return "n/a"
    return f"{(m[cost] / m['t0_integrated']) / (ref[cost] / ref['t0_integrated']):.2f}"


def table(a):
    """Markdown rows: a.presets against the reference on a.cases ("theta:f", f = 0 for NV)
    of the runs under a.runs (scene a.scene, Gamma a.gamma, a.nphase phase bins); the
    velocities' SEs widened by the window-to-window scatter a.window_scatter chooses
    (vibrochute.window_scatter.choose)."""
    scatter = choose(a.scene, getattr(a, "window_scatter", None))
    lines = [note(scatter) + f" Rule: a softened preset is valid for a vibrated case when t_sound / T <= "
             f"{preset_rule.SOUND_RULE:g} (H the reference bed's depth above the base's top); a preset with the "
             "study's contacts (reference, stiff) is valid at every f, whatever its t_sound / T, which is the "
             "reference's own. Measured: u_surface, u_mean and BVF (cycle means over the phase bins) "
             f"each within {AGREE:.0%} of the reference or within 2 SE; the vibration "
             f"effects (u_surface's relative rise, BVF's change) within {AGREE:.0%} of the reference's effect or 2 SE "
             f"(two beds at rest, velocities below {STATIC_SPEED:g} (g d)^1/2, agree in their velocities). BVF's {AGREE:.0%} (about 0.017) exceeds every "
             "vibration effect on it, which is why the BVF change is held to the reference's change. The u_x and "
             "sigma_zz profile differences (rms over phases and depths) are shown, not part of the verdict. Costs: the "
             "stage's total, in brackets per t0 integrated against the reference's (wall times of runs "
             "made at different times, on a shared machine and at other rank counts, are only "
             "indicative; atom-steps are exact). Sampled: the t0 each side's profiles averaged, from its stage's "
             "start (a case's start differs by preset: its own NV control's end; windows at different times after "
             "it may differ by what still changes slowly, a compacting bed); the last column compares the cycle means of "
             "u_surface over the overlap of the two windows (from each case's kept bulk series; at least "
             f"{common_window.MIN_CYCLES} cycles; SEs by blocking, widened as above), not part of the verdict. " + LOWER_BOUND_NOTE + " A difference with such an "
             "SE is written (at most z SE): its count of SEs is an upper bound.", "",
             "| preset | case | u_surface | u_mean | BVF | u_surface effect (preset / reference) | "
             "BVF change (preset / reference) | "
             "u_x rms (rms of diff / SE) | sigma_zz rms (rms of diff / SE) | t_sound / T (preset / reference) | "
             "atom-steps (x ref per t0) | wall time h (x ref per t0) | rule | measured (the rule) | "
             "sampled t0 (preset / reference) | u_surface over the t0 both sampled |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for case in a.cases.split():
        theta, freq = case.split(":")
        ref = measures(a, "reference", theta, freq, scatter)
        label = f"{theta} deg, " + ("NV" if float(freq) == 0 else f"f = {freq}")
        for preset in a.presets.split():
            m = measures(a, preset, theta, freq, scatter)
            if m is None or ref is None:
                missing = "reference" if ref is None else preset
                lines.append(f"| {preset} | {label} | {missing}: {not_finished(stage_of(a, missing, theta, freq))} "
                             "| | | | | | | | | | | | | |")
                continue
            effect = ""
            if "effect" in m and "effect" in ref:
                effect = f"{effect_cell(m, 'effect', 100, 2)} % / {effect_cell(ref, 'effect', 100, 2)} %"
            dilation = ""
            if "bvf_effect" in m and "bvf_effect" in ref:
                dilation = f"{effect_cell(m, 'bvf_effect', 1, 4)} / {effect_cell(ref, 'bvf_effect', 1, 4)}"
            pairs = phase_aligned(m, ref)
            ux = profile_difference(*pairs, "ux", (m["relative_scatter"], ref["relative_scatter"]))
            szz = profile_difference(*pairs, "s_zz")
            at_rest = both_at_rest(m, ref, "u_surface")
            ux_cell = "both at rest" if at_rest else f"{100 * ux['rms_rel']:.2f} % ({ux['rms_z']:.2f})"
            szz_cell = (f"{100 * szz['rms_rel']:.2f} % {AT_REST_SE}" if at_rest
                        else f"{100 * szz['rms_rel']:.2f} % ({szz['rms_z']:.2f})")
            sound = (f"{preset_rule.sound_over_period(ref, preset_rule.stiffness(m), freq):.3g} / "
                     f"{preset_rule.sound_over_period(ref, preset_rule.stiffness(ref), freq):.3g}"
                     if float(freq) > 0 else "")
            lines.append(
                f"| {preset} | {label} | "
                + " | ".join(scalar_cell(m, ref, k) for k in ("u_surface", "u_mean", "bvf"))
                + f" | {effect} | {dilation} | "
                f"{ux_cell} | {szz_cell} | "
                f"{sound} | "
                f"{m['atom_steps']:.3g} ({per_t0(m, ref, 'atom_steps')}) | "
                f"{m['wall_s'] / 3600:.3g} ({per_t0(m, ref, 'wall_s')}) | {rule_cells(preset, m, ref, freq)}{unsteady(m, ref)} | "
                f"{window_cell(m)} / {window_cell(ref)} | {common_cell(m, ref, freq, scatter)} |")
    return lines
