"""The validated fast path of a campaign: for each case the fastest accuracy preset that
the validity rule allows (vibrochute.preset_rule) and that no measured comparison with
the reference contradicts, the case's own or, for a vibrated case, its NV control's
(the case starts from that flow), else the reference; whether the numbers of the cases so
chosen are within AGREE of the reference's or within 2 SE (the reproduction's target),
and what the fast path costs: every stage it needs once, the chosen cases with their NV
controls and each preset tree's base and bed. The rule is decided before a preset's
case has run, from the reference's bed, so the fast path can be planned first."""
import os

from . import preset_rule
from .files import load_json
from .layout import scene_dir
from .preset_compare import AGREE, agreement, measures, stage_of
from .stage_report import costs, stage_summary

# The target for the whole reproduction at the fast path: at most this much wall
# time on the campaigns' machine (2 cores).
TARGET_WALL_H = 3.0


def choice(a, theta, freq, scatter):
    """(preset, why, its measures or None, the reference's or None) of one case: the
    first of a.presets (fastest first) the rule allows and no measurement contradicts;
    else the reference. The rule reads the reference case's bed, or before that case has
    run its NV control's."""
    ref = measures(a, "reference", theta, freq, scatter)
    bed = ref or measures(a, "reference", theta, 0, scatter)
    reasons = []
    for preset in a.presets.split():
        m = measures(a, preset, theta, freq, scatter)
        if float(freq) > 0:
            if bed is None:
                reasons.append(f"{preset}: the rule needs a reference stage of {theta} deg")
                continue
            ok, ratio = preset_rule.valid(preset, bed, freq, m)
            if not ok:
                reasons.append(f"{preset}: t_sound / T = {ratio:.2g} > {preset_rule.SOUND_RULE:g}")
                continue
        if m is not None and ref is not None:
            agrees, off = agreement(m, ref)
            if not agrees:
                reasons.append(f"{preset}: differs from the reference ({', '.join(off)})")
                continue
        if float(freq) > 0 and not nv_agrees(a, preset, theta, scatter):
            # its vibrated case starts from that flow and inherits its error
            reasons.append(f"{preset}: its NV control differs from the reference's")
            continue
        why = "NV: judged by the comparison" if float(freq) == 0 else "valid by the rule"
        why += ", agrees with the reference" if m is not None and ref is not None else ", not compared yet"
        return preset, "; ".join(reasons + [f"{preset}: {why}"]), m, ref
    return "reference", "; ".join(reasons) or "no preset asked for", ref, ref


def nv_agrees(a, preset, theta, scatter):
    """False when the preset's NV control of this angle has been compared with the
    reference's and differs; True when it agrees or has not been compared yet."""
    m, ref = measures(a, preset, theta, "0", scatter), measures(a, "reference", theta, "0", scatter)
    return m is None or ref is None or agreement(m, ref)[0]


def needed_stages(a, preset, theta, freq):
    """The stage folders a chosen case needs in its preset's tree: its base, bed, NV
    control and, when vibrated, the case itself."""
    tree = scene_dir(a.runs, a.scene, a.mode, preset)
    out = [os.path.join(tree, "base"), os.path.join(tree, "bed"), stage_of(a, preset, theta, 0)]
    return out + ([stage_of(a, preset, theta, freq)] if float(freq) > 0 else [])


def cost(stages):
    """(wall seconds, atom-steps, stages not finished, wall seconds the unfinished ones
    have run so far) of a set of stage folders."""
    wall = steps = so_far = 0.0
    missing = []
    for d in sorted(stages):
        s = stage_summary(d)
        if s is None:
            missing.append(d)
            meta = load_json(os.path.join(d, "meta.json"))
            so_far += costs(d, meta)["wall_s"] if meta else 0.0
            continue
        wall += s["wall_s"]
        steps += s["atom_steps"]
    return wall, steps, missing, so_far


def target_line(wall_s, so_far_s, unfinished, cores):
    """The 3 h target against the loop time spent: the wall time cannot be less than the
    loop time over the cores, so once that exceeds the target it is missed."""
    least = (wall_s + so_far_s) / cores / 3600
    if least > TARGET_WALL_H:
        verdict = f"NOT met: more than {TARGET_WALL_H:g} h already"
    elif unfinished:
        verdict = f"not decided yet ({unfinished} stages to finish)"
    else:
        verdict = "within reach only with every core busy throughout"
    return (f"Target: the whole reproduction at the fast path in at most {TARGET_WALL_H:g} h of wall time "
            f"on this machine. Its stages have run {(wall_s + so_far_s) / 3600:.3g} h of LIGGGHTS loop time "
            f"({so_far_s / 3600:.3g} h of it in stages not finished yet), at least {least:.3g} h of wall time "
            f"on {cores} cores: {verdict}.")


def versus(preset, m, ref):
    if m is None:
        return "not run yet (planned)"
    if preset == "reference":
        return "is the reference"
    if ref is None:
        return "reference not run"
    agrees, off = agreement(m, ref)
    return "within the target" if agrees else "OUTSIDE the target: " + ", ".join(off)


def warm_starts(a, stages):
    """The NV flows among the stages that started from another run's profile, and that
    profile: its cost belongs to whichever run made it."""
    out = []
    for d in sorted(stages):
        s = stage_summary(d)
        warm = (s or {}).get("meta", {}).get("warm_start") or {}
        if warm.get("kind") == "profile":
            out.append(f"`{os.path.relpath(d, a.runs)}` started from `{warm.get('file')}`")
    return out


def lines(a, scatter):
    """Markdown: the fast path case by case, its numbers against the reference's, and its
    cost (every stage it needs, once)."""
    out = ["### The validated fast path", "",
           f"Per case the fastest preset of `{a.presets}` valid by the rule and not contradicted by a "
           "measured comparison (the case's own, or its NV control's: the case starts from that flow), "
           f"else the reference; its numbers against the reference's (u_surface, u_mean, "
           f"BVF within {AGREE:.0%} or 2 SE, the vibration effect within {100 * AGREE:.0f} percentage points "
           "or 2 SE: the target), and the case's own cost.", "",
           "| case | preset | why | against the reference | wall time h | atom-steps |", "|---|---|---|---|---|---|"]
    stages = set()
    for case in a.cases.split():
        theta, freq = case.split(":")
        label = f"{theta} deg, " + ("NV" if float(freq) == 0 else f"f = {freq}")
        preset, why, m, ref = choice(a, theta, freq, scatter)
        stages.update(needed_stages(a, preset, theta, freq))
        spent = f"{m['wall_s'] / 3600:.3g} | {m['atom_steps']:.3g}" if m else " | "
        out.append(f"| {label} | {preset} | {why} | {versus(preset, m, ref)} | {spent} |")
    wall, steps, missing, so_far = cost(stages)
    out += ["", f"The fast path's stages (each case with its NV control, and each preset tree's base and bed, "
            f"each once): {len(stages) - len(missing)} of {len(stages)} finished, {wall / 3600:.3g} h of "
            f"LIGGGHTS loop time (summed over stages, whichever ran in parallel), {steps:.3g} atom-steps"
            + (f"; not finished: {len(missing)}." if missing else "."),
            "", target_line(wall, so_far, len(missing), a.cores)]
    starts = warm_starts(a, stages)
    if starts:
        out.append("Warm starts, whose profile's own run is not counted: " + "; ".join(starts) + ".")
    return out + [""]
