#!/usr/bin/env python3
"""Measure a scene's window-to-window scatter of the mean flow velocity on a long steady
run: the standard deviation of the means of back-to-back sample windows, relative to
their mean (vibrochute/window_scatter.py says why the profiles' SEs need it and how the
preset table, the findings and the report use it).

    python3 workflow/window_scatter.py SOURCE [SOURCE ...] --scene paper --theta 24 --from 1800[,T2 ...]
        [--window 200] [--every 10] [--out docs/measured/window-scatter-paper.json]

SOURCE: a flow stage directory (its LIGGGHTS logs), a vibrated one (whole cycles per
window: at a frequency whose period divides the window), or a flow-history CSV
(workflow/flow_history.py writes one beside its report). --from: the end of the first
window counted, t0: the windows must start where the run is steady, after its approach
(the report gives what the approach fit leaves at the first window's start); one time, or a
comma list with one per source. --window: the sample window the scatter is for (default:
the scene's nv_sample_time). Several sources (cases at one angle and other f, each with
its own mean and steady start) give one scatter, pooled: sqrt(sum (n - 1) s_i^2 / sum (n - 1))
of their relative standard deviations s_i over n windows each (two windows at least each,
and at least 2 degrees of freedom in all; one source needs 3 windows).

Writes the JSON (default docs/measured/window-scatter-SCENE.json) and a markdown report
beside it; exit 2 on unreadable input, a run given twice, or too few windows (3 for one run,
2 each for several).
"""
import argparse
import json
import math
import os
import shlex
import sys

from vibrochute import window_scatter as ws
from vibrochute.files import load_json, write_atomic
from vibrochute.layout import ROOT
from vibrochute.params import read_vars
from vibrochute.stats import fit_approach


def approach_residual(table, t_from, fit_from=200.0):
    """D exp(-t_from / tau) / u_inf of the fit u_inf - D exp(-t / tau) to the 10 t0 means
    from fit_from on: how much of the approach is left where the windows start."""
    pts = [(t, vx) for t, (vx, _) in sorted(table.items()) if t >= fit_from]
    if len(pts) < 6:
        return None
    tau, u_inf, d = fit_approach(pts)
    return tau, d * math.exp(-t_from / tau) / u_inf


def measure_one(source, t_from, a, least):
    """(thermo table, window means, (mean, sd)) of one source."""
    table = ws.thermo_windows(source, a.every)
    if not table:
        raise ValueError(f"{source}: no thermo rows")
    means = ws.window_means(table, t_from, a.window)
    result = ws.mean_and_sd(means, least)
    if result is None:
        raise ValueError(f"{source}: {len(means)} window(s) of {a.window:g} t0 ending at {t_from:g} t0 "
                         f"or later, expected at least {least} (the run ends at {max(table):g} t0)")
    if not result[0] > 0:
        raise ValueError(f"{source}: a mean velocity of {result[0]:g} over its windows, expected a flow "
                         "(> 0): a bed at rest has no relative scatter")
    return table, means, result


def froms_of(a):
    """--from per source: one value for all, or a comma list, one per source."""
    try:
        froms = [float(x) for x in a.t_from.split(",")]
    except ValueError:
        raise ValueError(f"--from {a.t_from}: expected a time in t0 or a comma list of them, one per source")
    if len(froms) == 1:
        froms *= len(a.source)
    if len(froms) != len(a.source):
        raise ValueError(f"--from {a.t_from}: expected one time or {len(a.source)} (one per source), "
                         f"found {len(froms)}")
    return froms


def measure(a):
    """[(source, from, table, means, (mean, sd))] and the pooled (relative, dof). One
    source needs MIN_WINDOWS windows; several, two each and MIN_WINDOWS - 1 degrees of
    freedom in all (a case at another f has its own mean: only its scatter is shared)."""
    real = [os.path.realpath(s) for s in a.source]
    twice = sorted({s for s, r in zip(a.source, real) if real.count(r) > 1})
    if twice:  # its windows would count twice
        raise ValueError(f"{', '.join(twice)}: given more than once, expected each run once")
    # two runs of two windows each already have the 2 degrees of freedom one run of 3 has
    least = ws.MIN_WINDOWS if len(a.source) == 1 else 2
    runs = [(src, t, *measure_one(src, t, a, least)) for src, t in zip(a.source, froms_of(a))]
    return runs, ws.pooled_relative([(mean, sd, len(means)) for *_, means, (mean, sd) in runs])


def source_lines(a, source, t_from, table, means, result):
    mean, sd = result
    # a vibrated case's velocity oscillates within each cycle: no monotonic approach to fit
    vibrated = os.path.isdir(source) and (load_json(os.path.join(source, "meta.json")) or {}).get("stage") == "vibrate"
    fit = None if vibrated else approach_residual(table, t_from - a.window)
    lines = [f"`{source}`: mean u_x of the flow particles (thermo, {a.every:g} t0 means) over back-to-back "
             f"{a.window:g} t0 windows ending at {t_from:g} t0 and after:", "",
             "| window / t0 | mean u_x / (g d)^1/2 |", "|---|---|"]
    lines += [f"| {t - a.window:g}-{t:g} | {m:.5g} |" for t, m in means]
    lines += ["", f"{len(means)} windows: mean {mean:.5g}, standard deviation {sd:.3g} = "
              f"**{sd / mean:.2%}** of the mean per {a.window:g} t0 window."]
    if fit:
        lines.append(f"The approach fit u_inf - D exp(-t / tau) (tau = {fit[0]:.3g} t0, from 200 t0 on) "
                     f"leaves {fit[1]:.2%} of u_inf at {t_from - a.window:g} t0, the start of the first window.")
    return lines + [""]


def report(a, command, runs, pooled):
    relative, dof = pooled
    entries = [{"source": src, "from_t0": t, "windows": len(means),
                "u_x": {"mean": mean, "sd": sd, "relative_scatter": sd / mean},
                "window_means": [{"t_end": te, "u_x": m} for te, m in means]}
               for src, t, _, means, (mean, sd) in runs]
    data = {"generated_by": "workflow/window_scatter.py", "command": command, "scene": a.scene,
            "theta": a.theta, "window_t0": a.window, "windows": sum(e["windows"] for e in entries),
            "u_x": {"relative_scatter": relative, "dof": dof}, "sources": entries}
    lines = [f"# Window-to-window scatter of the mean velocity, {a.scene} scene, {a.theta:g} degrees "
             "(generated by workflow/window_scatter.py)", "", f"Command: `{command}`.", ""]
    for run in runs:
        lines += source_lines(a, *run)
    pooled_text = (f"Pooled over the {len(runs)} runs (each about its own mean): " if len(runs) > 1 else "")
    lines.append(f"{pooled_text}**{relative:.2%}** of the mean velocity per {a.window:g} t0 window, "
                 f"{dof} degree(s) of freedom (a standard deviation so estimated is itself uncertain by about "
                 f"1 / sqrt(2 x {dof}) = {1 / math.sqrt(2 * dof):.0%}; back-to-back windows of a flow that "
                 "remembers its state for about a window are not independent, which makes it, if "
                 "anything, smaller than the truth).")
    return data, "\n".join(lines) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("source", nargs="+")
    p.add_argument("--scene", required=True)
    p.add_argument("--theta", type=float, required=True)
    p.add_argument("--from", dest="t_from", required=True,
                   help="end of the first window, t0; a comma list: one per source")
    p.add_argument("--window", type=float, help="window length, t0 (default: the scene's nv_sample_time)")
    p.add_argument("--every", type=float, default=10.0, help="thermo averaging, t0")
    p.add_argument("--out")
    a = p.parse_args(argv)
    command = "python3 workflow/window_scatter.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    try:
        if a.window is None:
            a.window = float(read_vars(os.path.join(ROOT, "workflow", "scenes"), "scene", a.scene)["nv_sample_time"])
        data, text = report(a, command, *measure(a))
    except (OSError, ValueError, KeyError) as exc:
        print(f"window_scatter: {exc}", file=sys.stderr)
        return 2
    out = a.out or ws.scene_file(a.scene)
    write_atomic(out, json.dumps(data, indent=1) + "\n")
    write_atomic(os.path.splitext(out)[0] + ".md", text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
