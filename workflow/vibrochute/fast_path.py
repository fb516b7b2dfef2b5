"""The validated fast path of a campaign: for each case the fastest accuracy preset that
the validity rule allows (vibrochute.preset_rule) and that no measured
comparison with the reference contradicts, else the reference; what the cases so chosen
cost in all, and whether their numbers are within AGREE of the reference's or within the
error bar (the reproduction's target). The rule is decided before a preset's case has
run, from the reference case's bed height and the preset's contacts, so the fast path of
a campaign can be planned before it is run."""
from . import preset_rule
from .preset_compare import AGREE, agreement, measures


def choice(a, theta, freq, scatter):
    """(preset, why, its measures or None, the reference's or None) of one case: the
    first of a.presets (fastest first) the rule allows and no measurement contradicts;
    else the reference. The rule reads the reference case's bed, or before that case has
    run its NV control's."""
    ref = measures(a, "reference", theta, freq, scatter)
    bed = ref or measures(a, "reference", theta, 0, scatter)
    reasons = []
    for preset in a.presets.split():
        if bed is None:
            reasons.append(f"{preset}: the rule needs a reference stage of {theta} deg")
            continue
        ok, ratio = preset_rule.valid(preset, bed, freq)
        if not ok:
            reasons.append(f"{preset}: t_sound / T = {ratio:.2g} > {preset_rule.SOUND_RULE:g}")
            continue
        m = measures(a, preset, theta, freq, scatter)
        if m is not None and ref is not None:
            agrees, off = agreement(m, ref)
            if not agrees:
                reasons.append(f"{preset}: differs from the reference ({', '.join(off)})")
                continue
        why = "valid by the rule" + ("" if m is None or ref is None else ", agrees with the reference")
        return preset, "; ".join(reasons + [f"{preset}: {why}"]), m, ref
    return "reference", "; ".join(reasons) or "no preset asked for", ref, ref


def lines(a, scatter):
    """Markdown: the fast path case by case, its cost in all, and its numbers against the
    reference's."""
    out = ["### The validated fast path", "",
           f"Per case the fastest preset of `{a.presets}` valid by the rule and not contradicted by a "
           "measured comparison, else the reference; its numbers against the reference's (within "
           f"{AGREE:.0%} or 2 SE: the target), and its cost.", "",
           "| case | preset | why | against the reference | wall time h | atom-steps |", "|---|---|---|---|---|---|"]
    wall = steps = 0.0
    missing = []
    for case in a.cases.split():
        theta, freq = case.split(":")
        label = f"{theta} deg, " + ("NV" if float(freq) == 0 else f"f = {freq}")
        preset, why, m, ref = choice(a, theta, freq, scatter)
        if m is None:
            missing.append(label)
            out.append(f"| {label} | {preset} | {why} | not run | | |")
            continue
        if preset == "reference":
            versus = "is the reference"
        elif ref is None:
            versus = "reference not run"
        else:
            versus = "within the target" if agreement(m, ref)[0] else "OUTSIDE the target"
        wall += m["wall_s"]
        steps += m["atom_steps"]
        out.append(f"| {label} | {preset} | {why} | {versus} | {m['wall_s'] / 3600:.3g} | {m['atom_steps']:.3g} |")
    out += ["", f"The fast path's cases that have run: {wall / 3600:.3g} h of LIGGGHTS loop time, "
            f"{steps:.3g} atom-steps" + (f"; not run yet: {', '.join(missing)}." if missing else "."), ""]
    return out
