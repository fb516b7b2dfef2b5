"""The validated fast path of a campaign: for each case the presets that the validity
rule allows (vibrochute.preset_rule) and that no measured comparison with the reference
contradicts, the case's own or, for a vibrated case, its NV control's (the case starts
from that flow), and the reference; of these the fastest per case (choice: the rule is
decided before a preset's case has run, from the reference's bed, so a campaign can be
planned first), then, once the stages have run, the combination whose stages cost the
least core time in all (plan); whether the numbers of the cases so chosen are within
AGREE of the reference's or within 2 SE (the reproduction's target), and what the fast
path costs: every stage it needs once, the chosen cases with their NV controls and each
preset tree's base and bed."""
import itertools
import math
import os

from . import preset_rule
from .files import load_json
from .layout import scene_dir
from .preset_compare import AGREE, agreement, measures, stage_of
from .stage_report import not_finished, stage_summary, stopped_text
from .stagedir import stopped
from .thermo import loop_totals
from .warm_start import start_kind

# The target for the whole reproduction at the fast path: at most this much wall
# time on the campaigns' machine, which has this many cores.
TARGET_WALL_H = 3.0
TARGET_CORES = 2


def options(a, theta, freq, scatter):
    """([(preset, allowed, why, its measures or None)] for a.presets, fastest first; the
    reference case's measures or None). A preset is allowed when the rule allows it, no
    measurement contradicts it (its case's own comparison, or its NV control's: the case
    starts from that flow) and its case did not stop at its MAX_TIME without a steady
    sample (unsteady, or steady too late to sample). The rule reads the reference case's
    bed, or before that case has run its NV control's."""
    ref = measures(a, "reference", theta, freq, scatter)
    bed = ref or measures(a, "reference", theta, 0, scatter)
    out = []
    for preset in a.presets.split():
        m = measures(a, preset, theta, freq, scatter)
        out.append((preset, *verdict(a, preset, theta, freq, scatter, m, ref, bed), m))
    return out, ref


def verdict(a, preset, theta, freq, scatter, m, ref, bed):
    """(allowed, why) of one preset's case (options)."""
    record = given_up(a, preset, theta, freq) if m is None else None
    if record:  # it had its chance: not shown to agree
        return False, stopped_text(record)
    if float(freq) > 0:
        if bed is None:
            return False, f"the rule needs a reference stage of {theta} deg"
        ok, ratio = preset_rule.valid(preset, bed, freq, m)
        if not ok:
            return False, f"t_sound / T = {ratio:.2g} > {preset_rule.SOUND_RULE:g}"
    if m is not None and ref is not None:
        agrees, off = agreement(m, ref)
        if not agrees:
            return False, f"differs from the reference ({', '.join(off)})"
    if float(freq) > 0 and not nv_agrees(a, preset, theta, scatter):
        # its vibrated case starts from that flow and inherits its error
        return False, "its NV control differs from the reference's"
    why = "NV: judged by the comparison" if float(freq) == 0 else "valid by the rule"
    return True, why + (", agrees with the reference" if m is not None and ref is not None else ", not compared yet")


def choice(a, theta, freq, scatter, found=None):
    """(preset, why, its measures or None, the reference's or None) of one case: the
    first preset `options` allows (`found`: its result, when already known), else the
    reference."""
    entries, ref = found or options(a, theta, freq, scatter)
    reasons = []
    for preset, allowed, why, m in entries:
        reasons.append(f"{preset}: {why}")
        if allowed:
            return preset, "; ".join(reasons), m, ref
    record = given_up(a, "reference", theta, freq) if ref is None else None
    if record:  # then no preset can be compared here either
        reasons.append(f"reference: {stopped_text(record)}")
    return "reference", "; ".join(reasons) or "no preset asked for", ref, ref


# Plans compared at most (every combination of the cases' allowed presets); beyond that
# the choices stand unoptimised, and the report says so
MAX_PLANS = 1 << 14


def plan(a, scatter):
    """({case: (preset, why, measures, reference's measures)} of a.cases, a note on how
    the plan was decided): each case's choice, unless another combination of the presets
    `options` allows (the reference among them) needs less core time in all, every stage
    counted once: a faster preset's case can cost more in all when its NV control, base
    and bed run for it alone while the reference's run for other cases anyway. Every
    combination is costed (one case's move alone may save nothing while two together
    do). Only combinations whose stages of unknown cost (not finished, or kept no logs)
    are those of the choices' own plan are compared: those costs then cancel."""
    cases = a.cases.split()
    found = {c: options(a, *c.split(":"), scatter) for c in cases}
    first = {c: choice(a, *c.split(":"), scatter, found[c]) for c in cases}
    alternatives = [[(p, m) for p, allowed, _, m in found[c][0] if allowed] + [("reference", found[c][1])]
                    for c in cases]
    if math.prod(len(x) for x in alternatives) > MAX_PLANS:
        return first, f"not optimised: more than {MAX_PLANS} combinations of the allowed presets"
    saved, combo, unknown = cheapest(a, cases, {c: first[c][0] for c in cases}, alternatives)
    picks = dict(first)
    moved = [c for c, (p, _) in zip(cases, combo) if p != first[c][0]]
    for case, (preset, m) in zip(cases, combo):
        if case in moved:
            why = (f"{first[case][1]}; {preset} taken instead of {first[case][0]}: with the moves at "
                   f"{', '.join(moved)} together the path's stages cost {saved / 3600:.3g} h less core time in all")
            picks[case] = (preset, why, m, first[case][3])
    note = (f"decided among the plans that share the choices' {len(unknown)} stage(s) of unknown cost (not finished, "
            "or without logs)" if unknown else "")
    return picks, note


def cheapest(a, cases, chosen, alternatives):
    """(core seconds saved, the cheapest combination of `alternatives` [(preset, measures)
    per case], the stages of unknown cost) against the plan `chosen` ({case: preset}): the
    combinations whose stages of unknown cost are the chosen plan's, a saving of more than
    a second (below, noise); the chosen plan itself (saving 0) when none saves."""
    core_of = stage_costs()
    start, unknown = plan_cost(a, chosen, core_of)
    best, best_combo = start, [(chosen[c], None) for c in cases]
    for combo in itertools.product(*alternatives):
        total, its_unknown = plan_cost(a, {c: p for c, (p, _) in zip(cases, combo)}, core_of)
        if its_unknown == unknown and total < best - 1.0:
            best, best_combo = total, combo
    return start - best, best_combo, unknown


def stage_costs():
    """A memo of one stage's core seconds, None where not known (not finished, or finished
    without LIGGGHTS logs): the plans share stages."""
    memo = {}

    def core_of(d):
        if d not in memo:
            c = cost({d})
            memo[d] = None if c["missing"] or c["unknown"] else c["spent"][d][1]
        return memo[d]
    return core_of


def plan_cost(a, presets, core_of):
    """(core seconds of the stages of known cost, the set of those of unknown cost) of
    every stage the cases' presets ({case: preset}) need, each once."""
    stages = set()
    for case, preset in presets.items():
        stages.update(needed_stages(a, preset, *case.split(":")))
    known = {d: core_of(d) for d in stages}
    return sum(v for v in known.values() if v is not None), frozenset(d for d, v in known.items() if v is None)


def given_up(a, preset, theta, freq):
    """The record of a preset's case that auto_cycles stopped at its MAX_TIME without a
    steady sample (vibrochute.stagedir.stopped), else None."""
    return stopped(stage_of(a, preset, theta, freq))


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
    """What a set of stage folders cost: loop seconds and atom-steps of the finished ones,
    the ones not finished (not run, or running), the finished ones that kept no LIGGGHTS
    logs (their cost is unknown), and per folder the loop and core seconds spent so far
    (finished or not)."""
    out = {"wall_s": 0.0, "atom_steps": 0.0, "missing": [], "unknown": [], "spent": {}}
    for d in sorted(stages):
        s = stage_summary(d)
        if s is None:
            totals = loop_totals(d)
            out["spent"][d] = (totals.wall, totals.core_s)
            out["missing"].append(d)
            continue
        out["spent"][d] = (s["wall_s"], s["core_s"])
        out["wall_s"] += s["wall_s"]
        out["atom_steps"] += s["atom_steps"]
        if s["wall_s"] == 0:
            out["unknown"].append(d)
    return out


def target_line(chains, c, cores):
    """The wall-time target against what the stages have spent. The wall time cannot be
    less than the longest chain of stages that run one after another (base, bed, NV
    flow, case: a stage's loop time is wall time), nor than all their core time shared
    by the cores; once either passes the target it is missed."""
    chain_s = max((sum(c["spent"][d][0] for d in chain) for chain in chains), default=0.0)
    core_s = sum(core for _, core in c["spent"].values())
    least = max(chain_s, core_s / cores) / 3600
    if least > TARGET_WALL_H:
        verdict = f"NOT met: more than {TARGET_WALL_H:g} h already"
    elif c["missing"]:
        verdict = f"not decided yet ({len(c['missing'])} stages to run or finish)"
    elif c["unknown"]:
        verdict = f"not decided ({len(c['unknown'])} finished stages kept no logs: their cost is unknown)"
    else:
        verdict = ("not excluded by these bounds; whether it was met depends on how the runs shared "
                   "the machine (their elapsed time is not measured here)")
    return (f"Target: the whole reproduction at the fast path in at most {TARGET_WALL_H:g} h of wall time "
            f"on a {cores}-core machine. Its stages have spent so far {chain_s / 3600:.3g} h of loop time in "
            f"the longest chain that runs one stage after another (base, bed, NV flow, case) and "
            f"{core_s / 3600:.3g} h of core time in all (loop time x ranks{ranks_note(c)}), so at least {least:.3g} h of "
            f"wall time: {verdict}.")


def ranks_note(c):
    """How many ranks the stages ran on, when one number: core time is then loop time x it."""
    per = [core / loop for loop, core in c["spent"].values() if loop > 0]
    ranks = {round(x) for x in per}
    if len(ranks) != 1 or any(abs(x - round(x)) > 1e-6 for x in per):
        return ""  # mixed, or a stage whose runs used different counts
    n = ranks.pop()
    return f"; every stage on {n} rank" + ("" if n == 1 else "s")


def largest_stages(c, runs, n=3):
    """Where the time goes: the n stages that spent the most core time, with how long each
    ran and from when it was steady (a transient of a few relaxation times, about 220 t0
    each, costs more than the window sampled after it)."""
    top = sorted(((d, x) for d, x in c["spent"].items() if x[1] > 0), key=lambda kv: -kv[1][1])[:n]
    parts = []
    for d, (_, core_s) in top:
        s = stage_summary(d)
        ran = f"{s['ran_t0']:.4g} t0 run, {s['steady'] or 'no steady test'}" if s else "not finished"
        parts.append(f"`{os.path.relpath(d, runs)}` {core_s / 3600:.3g} h ({ran})")
    return "Most of that core time: " + "; ".join(parts) + "."


def versus(preset, m, ref, stage_dir=None):
    if m is None:
        if stage_dir is not None and stopped(stage_dir):
            return not_finished(stage_dir)  # stopped at its MAX_TIME: it will not finish by itself
        started = stage_dir is not None and os.path.exists(os.path.join(stage_dir, "meta.json"))
        return "not finished yet" if started else "not run yet (planned)"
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
        meta = load_json(os.path.join(d, "meta.json")) or {}
        flow_init = (meta.get("params") or {}).get("flow_init")
        if meta.get("stage") == "flow" and start_kind(flow_init) == "profile":  # finished or not
            out.append(f"`{os.path.relpath(d, a.runs)}` started from `{flow_init}`")
    return out


def lines(a, scatter):
    """Markdown: the fast path case by case, its numbers against the reference's, and its
    cost (every stage it needs, once)."""
    out = ["### The fast path (validated where compared)", "",
           f"Per case the fastest preset of `{a.presets}` valid by the rule and not contradicted by a "
           "measured comparison (the case's own, or its NV control's: the case starts from that flow) "
           "and not stopped at its MAX_TIME without a steady sample, "
           "else the reference; then, of every combination of the presets so allowed per case (the reference "
           "among them), the one whose stages cost the least core time in all, each stage once (a case's NV "
           "control and tree may run for other cases anyway); "
           f"its numbers against the reference's (u_surface, u_mean, "
           f"BVF within {AGREE:.0%} or 2 SE, the vibration effects (u_surface's rise, BVF's change) within "
           f"{AGREE:.0%} of the reference's effect or 2 SE: the target), and the case's own cost. A choice stands only where its row says it agrees "
           "with the reference; \"not compared yet\" is the rule's choice, untested.", "",
           "| case | preset | why | against the reference | wall time h | atom-steps |", "|---|---|---|---|---|---|"]
    stages, chains = set(), []
    picks, plan_note = plan(a, scatter)
    for case in a.cases.split():
        theta, freq = case.split(":")
        label = f"{theta} deg, " + ("NV" if float(freq) == 0 else f"f = {freq}")
        preset, why, m, ref = picks[case]
        chains.append(needed_stages(a, preset, theta, freq))
        stages.update(chains[-1])
        spent = f"{m['wall_s'] / 3600:.3g} | {m['atom_steps']:.3g}" if m else " | "
        out.append(f"| {label} | {preset} | {why} | {versus(preset, m, ref, chains[-1][-1])} | {spent} |")
    c = cost(stages)
    missing = c["missing"]
    out += ["", f"The fast path's stages (each case with its NV control, and each preset tree's base and bed, "
            f"each once): {len(stages) - len(missing)} of {len(stages)} finished, {c['wall_s'] / 3600:.3g} h of "
            f"LIGGGHTS loop time (summed over the finished stages, whichever ran in parallel), "
            f"{c['atom_steps']:.3g} atom-steps"
            + (f"; not finished: {len(missing)}." if missing else ".")
            + (f" The plan was {plan_note}." if plan_note else "")
            + (" Finished stages that kept no LIGGGHTS logs, their cost not known and counted as 0: "
               + ", ".join(f"`{os.path.relpath(d, a.runs)}`" for d in c["unknown"]) + "." if c["unknown"] else ""),
            "", target_line(chains, c, a.cores) + " " + largest_stages(c, a.runs)]
    starts = warm_starts(a, stages)
    if starts:
        out += ["", "Warm starts, whose profile's own run is not counted: " + "; ".join(starts) + "."]
    return out + [""]
