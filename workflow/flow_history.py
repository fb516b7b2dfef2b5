#!/usr/bin/env python3
"""Mean flow velocity and kinetic energy against time of a flow stage, from its
LIGGGHTS logs (all attempts, in order), as a table: the evidence for (or against) a
steady state. Writes docs/measured/flow-history-<name>.md.

    python3 workflow/flow_history.py RUNS/paper-particles/theta24/flow --name paper-24 [--every 10]
        [--compare OTHER_FLOW_DIR --compare-label LABEL] [--until T]

--compare adds the same columns of a second flow stage of the same scene (another
accuracy preset, say), or of a CSV this script wrote for one, at the same times, and
their ratios.

Without --compare the report ends with the steadiness evidence for the stage's NV
sample window: the straight-line trend of the window means over the last stretches of
the run (slope, its standard error, the drift over the stretch relative to the mean),
and a fit u(t) = u_inf - D exp(-t / tau) to the approach (from --fit-from on) with what
it extrapolates for the start of the NV sample window (meta.json: flow_time -
nv_sample_time). The trend is measured; the extrapolation is a model.

--until T reads the thermo up to T t0 only: the history of a flow at an earlier
duration, e.g. while it is being continued to a longer one (the NV sample window is
then the nv_sample_time before T).
"""
import argparse
import math
import os
import subprocess
import sys

from vibrochute.files import atomic_path, load_json, write_atomic
from vibrochute.layout import ROOT
from vibrochute.stats import fit_approach, trend
from vibrochute.thermo import stage_thermo


def windowed(rows, every):
    """{window end time: (mean u_x, mean KE per particle)} over windows of `every` t0."""
    out, window, t_next = {}, [], every
    for t, ke, vx in rows:
        window.append((ke, vx))
        if t >= t_next:
            n = len(window)
            out[t_next] = (sum(w[1] for w in window) / n, sum(w[0] for w in window) / n)
            window, t_next = [], t_next + every
    return out


def compared(path, every):
    """Window means of a second flow stage directory, or of a flow-history CSV this
    script wrote before (t,ux_mean,ke_pp: a run whose files are gone)."""
    if os.path.isdir(path):
        return windowed(stage_thermo(path), every)
    with open(path) as f:
        head = f.readline().strip()
        if head != "t,ux_mean,ke_pp":
            sys.exit(f"flow_history: {path}:1: expected the header t,ux_mean,ke_pp, found {head!r}")
        out = {}
        for lineno, line in enumerate(f, 2):
            try:
                t, vx, ke = (float(x) for x in line.split(","))
            except ValueError:
                sys.exit(f"flow_history: {path}:{lineno}: expected three numbers, found {line.strip()!r}")
            out[t] = (vx, ke)
    return out


def steadiness(table, stage_dir, fit_from, until=None):
    """Markdown lines: trends over the last stretches and the approach fit; and the fit
    (tau, u_inf, D) or None."""
    pts = [(t, vx) for t, (vx, _) in sorted(table.items())]
    kes = [(t, ke) for t, (_, ke) in sorted(table.items())]
    t_end = pts[-1][0]
    lines = ["", "## Steadiness of the mean velocity and kinetic energy", "",
             "Straight-line trend of the window means over the last stretches (windows taken as "
             "independent): a steady flow has slopes within about 2 SE of zero.", "",
             "| series | stretch / t0 | windows | slope per t0 | SE of slope | slope / SE "
             "| drift over stretch / mean |",
             "|---|---|---|---|---|---|---|"]
    for label, series in (("mean u_x / (g d)^1/2", pts), ("KE per particle / (m g d)", kes)):
        for width in (100, 200, 400):
            sel = [p for p in series if p[0] > t_end - width]
            if len(sel) >= 4 and width < t_end:
                fit = trend(sel)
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


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage_dir")
    p.add_argument("--name", required=True)
    p.add_argument("--every", type=float, default=10.0, help="table spacing, t0")
    p.add_argument("--compare", help="a second flow stage directory, or a flow-history CSV")
    p.add_argument("--compare-label", default="other")
    p.add_argument("--fit-from", type=float, default=200.0,
                   help="start of the exponential-approach fit, t0")
    p.add_argument("--until", type=float, help="read the thermo up to this time only, t0")
    a = p.parse_args()
    rows = stage_thermo(a.stage_dir, a.until)
    if not rows:
        sys.exit(f"flow_history: no thermo rows in {a.stage_dir}"
                 + (f" up to {a.until:g} t0" if a.until is not None else ""))
    table = windowed(rows, a.every)
    other = compared(a.compare, a.every) if a.compare else {}
    cmd = f"python3 workflow/flow_history.py {a.stage_dir} --name {a.name} --every {a.every:g}"
    if a.compare:
        cmd += f" --compare {a.compare} --compare-label {a.compare_label}"
    if a.until is not None:
        cmd += f" --until {a.until:g}"
    lines = [f"# Flow history: {a.name} (generated by workflow/flow_history.py)", "",
             f"Command: `{cmd}`.",
             f"Thermo of the flow stage up to t = {rows[-1][0]:g} t0 (of the planned run), averaged over "
             f"windows of {a.every:g} t0.", ""]
    head = "| t / t0 | mean u_x / (g d)^1/2 | KE per particle / (m g d) |"
    rule = "|---|---|---|"
    if a.compare:
        head += f" {a.compare_label}: mean u_x | {a.compare_label}: KE | u_x ratio | KE ratio |"
        rule += "---|---|---|---|"
    lines += [head, rule]
    for t, (vx, ke) in sorted(table.items()):
        line = f"| {t:g} | {vx:.4g} | {ke:.4g} |"
        if a.compare and t in other:
            vo, ko = other[t]
            line += f" {vo:.4g} | {ko:.4g} | {vo / vx:.3f} | {ko / ke:.3f} |"
        elif a.compare:
            line += " | | | |"
        lines.append(line)
    if not a.compare:
        more, constants = steadiness(table, a.stage_dir, a.fit_from, a.until)
        lines += more
        figure(table, a.name, constants, a.fit_from)
        lines += ["", f"Figure: `flow-history-{a.name}.png` (data: `flow-history-{a.name}.csv`)."]
    out = os.path.join(ROOT, "docs", "measured", f"flow-history-{a.name}.md")
    write_atomic(out, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
