"""The report of workflow/flow_history.py: a flow stage's mean velocity and kinetic energy
against time (window means of its thermo), beside a second stage's; the flow check's
thermo criterion over sliding windows; the steadiness evidence of the NV sample window
(trends, approach fit) and its figure."""
import math
import os
import shlex
import subprocess
import sys

from vibrochute.files import atomic_path, load_json, write_atomic
from vibrochute.flow_criterion import KE_TOL, U_TOL, thermo_criterion
from vibrochute.layout import ROOT
from vibrochute.stats import fit_approach, trend
from vibrochute.window_scatter import mean_and_sd, thermo_windows, window_means, windowed


def compared(path, every):
    """Window means of a second flow stage directory, or of a flow-history CSV this
    script wrote before (a run whose files are gone)."""
    try:
        return thermo_windows(path, every)
    except (OSError, ValueError) as exc:
        sys.exit(f"flow_history: {exc}")


def steadiness(table, stage_dir, fit_from, until=None):
    """Markdown lines: trends over the last stretches and the approach fit; and the fit
    (tau, u_inf, D) or None."""
    pts = [(t, vx) for t, (vx, _) in sorted(table.items())]
    kes = [(t, ke) for t, (_, ke) in sorted(table.items())]
    t_end = pts[-1][0]
    lines = ["", "## Steadiness of the mean velocity and kinetic energy", "",
             "Straight-line trend of the window means over the last stretches (the slope's SE "
             "from the blocking analysis of the residuals: the flow remembers its state longer "
             "than a window): a steady flow has slopes within about 2 SE of zero.", "",
             "| series | stretch / t0 | windows | slope per t0 | SE of slope | slope / SE "
             "| drift over stretch / mean |",
             "|---|---|---|---|---|---|---|"]
    for label, series in (("mean u_x / (g d)^1/2", pts), ("KE per particle / (m g d)", kes)):
        for width in (100, 200, 400):
            sel = [p for p in series if p[0] > t_end - width]
            if len(sel) >= 4 and width < t_end:
                fit = trend(sel, correlated=True)
                slope, se, mu = fit.slope, fit.slope_se, fit.mean
                # a noiseless series (a bed at rest) has no SE: its slope is exact
                ratio = f"{slope / se:+.2f}" if se > 0 else "exact"
                drift = f"{slope * width / mu:+.2%}" if mu != 0 else "n/a"
                lines.append(f"| {label} | {t_end - width:g}-{t_end:g} | {len(sel)} | {slope:.3g} | {se:.2g} | "
                             f"{ratio} | {drift} |")
    fit = [p for p in pts if p[0] >= fit_from]
    meta_path = os.path.join(stage_dir, "meta.json")
    constants = None
    if len(fit) >= 6:
        tau, u_inf, d = constants = fit_approach(fit)
        lines += ["", f"Fit u(t) = u_inf - D exp(-t / tau) to the windows from {fit_from:g} t0 on: "
                  f"u_inf = {u_inf:.4g} (g d)^1/2, D = {d:.3g}, tau = {tau:.3g} t0."]
        meta = load_json(meta_path)
        if meta:
            p = meta.get("params", meta)
            try:
                end = until if until is not None else float(p["flow_time"])
                t_s = end - float(p["nv_sample_time"])
                gap = d * math.exp(-t_s / tau)
                lines.append(f"Extrapolated to the start of the NV sample window (t = {t_s:g} t0): "
                             f"u_inf - u = {gap:.2g} (g d)^1/2, {gap / u_inf:.2%} of u_inf.")
            except (KeyError, ValueError):
                pass
    return lines, constants


def criterion_cells(rows, t_end, width, every):
    """The thermo criterion over (t_end - width, t_end] of window-mean rows (t, KE, u_x):
    markdown cells (u_x and KE slope / SE and drift, verdict) and whether it passed, or None."""
    if not rows or rows[-1][0] < t_end - 1e-9:
        return None
    verdicts, error = thermo_criterion(rows, t_end - width, t_end, every, U_TOL, KE_TOL)
    if error:
        return None
    ok = all(v["steady"] for v in verdicts.values())
    cells = " | ".join(f"{v['slope_over_se']:+.2f}, {v['relative_drift']:+.2%}" for v in verdicts.values())
    return f"{cells} | {'passes' if ok else 'fails'}", ok


def pass_section(table, other, label, step, width, every, scatter_from=None):
    """Markdown lines: the thermo criterion at window ends every `step` t0, for this run
    and the compared one, and the first window each passes."""
    lines = ["", f"## When the flow check's thermo criterion passes (windows of {width:g} t0)", "",
             f"The criterion of workflow/flow_check.py (a drift below {U_TOL:.1%} in u_x and {KE_TOL:.1%} in KE "
             f"over the window, its SE (from blocking) below the same) applied to the {every:g} t0 "
             "window means of both runs; cells: slope / SE, drift over the window / mean.", "",
             "| window / t0 | u_x | KE | verdict |" + (f" {label}: u_x | {label}: KE | {label}: verdict |" if other else ""),
             "|---|---|---|---|" + ("---|---|---|" if other else "")]
    t_last = max(max(table), max(other) if other else 0.0)
    rows, other_rows = ([(t, ke, vx) for t, (vx, ke) in sorted(tab.items())] for tab in (table, other))
    first = {}
    t = width
    while t <= t_last + 1e-9:
        here = criterion_cells(rows, t, width, every)
        there = criterion_cells(other_rows, t, width, every) if other else None
        if here or there:
            lines.append(f"| {t - width:g}-{t:g} | " + (here[0] if here else "| |") +
                         ((" | " + (there[0] if there else "| |")) if other else "") + " |")
            for key, res in (("this run", here), (label, there)):
                if res and res[1] and key not in first:
                    first[key] = t
        t += step
    lines.append("")
    for key, tab in [("this run", table)] + ([(label, other)] if other else []):
        if key not in first:
            lines.append(f"- {key}: passes over none of these windows.")
            continue
        lines.append(f"- {key}: first passes over the window ending at {first[key]:g} t0"
                     + window_scatter(tab, max(first[key], scatter_from or 0.0), width) + ".")
    return lines


def window_scatter(table, t_first, width):
    """The scatter of mean u_x between back-to-back windows ending at t_first and after
    (the first passing one, or --scatter-from when later): how far a window's mean
    wanders in a flow the criterion calls steady."""
    means = window_means(table, t_first, width)
    result = mean_and_sd(means)
    if result is None:
        return ""
    mean, sd = result
    return (f"; the {len(means)} back-to-back {width:g} t0 windows ending at {t_first:g} t0 and after have mean u_x "
            f"{mean:.4g}, scattered by {sd / mean:.2%} (standard deviation of the window means)")


def figure(table, name, constants, fit_from):
    """docs/measured/flow-history-NAME.csv and .png (gnuplot; a failure stops the script)."""
    base = os.path.join(ROOT, "docs", "measured", f"flow-history-{name}")
    write_atomic(base + ".csv", "t,ux_mean,ke_pp\n" +
                 "".join(f"{t:g},{vx:.6g},{ke:.6g}\n" for t, (vx, ke) in sorted(table.items())))
    tau, u_inf, d = constants if constants else (1.0, float("nan"), 0.0)
    with atomic_path(base + ".png") as tmp:
        res = subprocess.run(["gnuplot", "-e", f"csv='{base}.csv'; out='{tmp}'; title='flow stage {name}'; "
                              f"uinf={u_inf!r}; dd={d!r}; tau={tau!r}; tfit={fit_from!r}",
                              os.path.join(ROOT, "workflow", "plots", "flow_history.gp")],
                             capture_output=True, text=True)
        if res.returncode != 0:
            sys.exit(f"flow_history: gnuplot failed:\n{res.stderr}")


def command_line(a):
    """The command that writes this report, as the report quotes it (quoted for a shell:
    a label may have spaces)."""
    q = shlex.quote
    cmd = f"python3 workflow/flow_history.py {q(a.stage_dir)} --name {q(a.name)} --every {a.every:g}"
    if a.compare:
        cmd += f" --compare {q(a.compare)} --compare-label {q(a.compare_label)}"
    if a.until is not None:
        cmd += f" --until {a.until:g}"
    if a.pass_every:
        cmd += f" --pass-every {a.pass_every:g}" + (f" --pass-window {a.pass_window:g}" if a.pass_window else "")
        cmd += f" --scatter-from {a.scatter_from:g}" if a.scatter_from else ""
    return cmd


def history_table(table, other, label):
    """Window means of the stage, one row per window, and with a compared stage (label
    not None) its window means where it has them (`other`) and their ratios."""
    head = "| t / t0 | mean u_x / (g d)^1/2 | KE per particle / (m g d) |"
    rule = "|---|---|---|"
    if label is not None:
        head += f" {label}: mean u_x | {label}: KE | u_x ratio | KE ratio |"
        rule += "---|---|---|---|"
    lines = [head, rule]
    for t, (vx, ke) in sorted(table.items()):
        line = f"| {t:g} | {vx:.4g} | {ke:.4g} |"
        if t in other:
            vo, ko = other[t]
            line += f" {vo:.4g} | {ko:.4g} | {vo / vx:.3f} | {ko / ke:.3f} |"
        elif label is not None:
            line += " | | | |"
        lines.append(line)
    return lines


def report(a, rows):
    """The report for the parsed command line `a` and the stage's thermo rows: its
    markdown lines, and what its figure shows ((window means, the approach fit's
    constants) or None with --compare, which has no figure; figure() draws it)."""
    table = windowed(rows, a.every)
    other = compared(a.compare, a.every) if a.compare else {}
    lines = [f"# Flow history: {a.name} (generated by workflow/flow_history.py)", "",
             f"Command: `{command_line(a)}`.",
             f"Thermo of the flow stage up to t = {rows[-1][0]:g} t0 (of the planned run), averaged over "
             f"windows of {a.every:g} t0.", ""]
    lines += history_table(table, other, a.compare_label if a.compare else None)
    if a.pass_every:
        meta = load_json(os.path.join(a.stage_dir, "meta.json")) or {}
        width = a.pass_window or float(meta.get("params", {}).get("nv_sample_time", 200))
        lines += pass_section(table, other, a.compare_label, a.pass_every, width, a.every, a.scatter_from)
    if a.compare:
        return lines, None
    more, constants = steadiness(table, a.stage_dir, a.fit_from, a.until)
    lines += more + ["", f"Figure: `flow-history-{a.name}.png` (data: `flow-history-{a.name}.csv`)."]
    return lines, (table, constants)
