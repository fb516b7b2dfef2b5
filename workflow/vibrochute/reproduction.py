"""The reproduction report (make reproduction): for each figure of the study's section 4
our figure of the same case with the study's statement and our numbers beside it, the
study's headline statements against our findings, the findings table with a row per
case, the headline numbers, how each NV control ended, each accuracy preset's campaign
against the reference case by case, and what every case of each campaign cost.
Every number is read from a file the pipeline wrote (bulk.csv and the other outputs of
chutepost, meta.json, steady.json, flow-check.json, the LIGGGHTS logs) or computed from
them here (the findings, by vibrochute.findings as workflow/findings.py does); nothing is
typed in here."""
import argparse
import glob
import math
import os
import shutil
import time

from .casedata import LOWER_BOUND_NOTE, STATIC_SPEED, UNDECIDED, VERDICTS, Run, cell, ratio, read_rows, value_of
from .files import load_json, write_atomic
from .layout import case_dir, flow_dir, scene_dir
from .findings import findings_of
from . import fast_path
from .preset_compare import table
from .stage_report import (approach, bulk_at, costs, early_sample, not_finished, nv_control, stage_summary,
                           stopped_text, window_check)
from .stagedir import stopped
from .window_scatter import choose, note
from .steady_test import test_in_force

# The study's figures of section 4: (figure, angle, frequency or None for all, our
# figure file, the study's statement, the finding rows (prefixes) that test it).
FIGURES = [
    ("3a", "19", None, "plots/velocity_by_frequency.png",
     "19 deg at T/2: nearly static at f = 10, flows at f = 1, 0.2, 0.1; faster as f falls",
     ["vibrated at f <= 1 the bed flows", "faster as f falls", "at f = 10 nearly static"]),
    ("3b", "24", None, "plots/velocity_by_frequency.png",
     "24 deg: vibration changes the mobility only at f = 0.2 and 0.1",
     ["f = 0.1: surface velocity", "f = 0.2: surface velocity", "f = 1: surface velocity",
      "f = 10: surface velocity"]),
    ("4", "19", "0.1", "plots/velocity_phi.png",
     "19 deg, f = 0.1: u_x largest at T/2, smallest at 0/T; phi stays near its static value",
     ["f = 0.1: velocity peaks", "f = 0.1: volume fraction"]),
    ("5", "19", "0.1", "plots/network.png",
     "19 deg, f = 0.1: force networks span the bed at all phases, strongest at 3T/4",
     ["f = 0.1: a force network spans"]),
    ("6", "19", "0.1", "plots/stress.png",
     "19 deg, f = 0.1: stresses 0.5x at T/4 and 1.5x at 3T/4 of static; stress ratio unchanged",
     ["f = 0.1: stresses scale", "f = 0.1: stress ratio"]),
    ("7", "19", "0.1", "plots/balance.png",
     "19 deg, f = 0.1: the normal momentum balance A/B is close to 1; C/D about 0.5 at T/4, 1.5 at 3T/4",
     ["f = 0.1: A/B", "f = 0.1: tangential balance"]),
    ("8", "19", "0.1", "plots/flowcurve.png",
     "19 deg, f = 0.1: P*-g* data between the quasi-static and inertial master curves",
     ["f = 0.1: flow-curve data between"]),
    ("8", "24", "0.1", "plots/flowcurve.png",
     "24 deg: NV data on the inertial branch; vibrated data deviate from the master curve",
     ["NV: data on the inertial branch", "f = 0.1: flow-curve data deviate"]),
    ("9", "24", "0.1", "plots/velocity_phi.png",
     "24 deg: Bagnold NV profile, BVF about 0.57; vibrated u_surface up to 15 % higher, "
     "the bed compresses and dilates",
     ["NV: Bagnold", "NV: bulk volume fraction", "f = 0.1: surface velocity",
      "f = 0.1: the bed compresses", "f = 0.1: phi lower"]),
    ("10", "24", "0.1", "plots/network.png",
     "24 deg, f = 0.1: binary collisions dominate, especially at T/4 and T/2",
     ["f = 0.1: binary collisions"]),
    ("11", "24", "0.1", "plots/stress.png",
     "24 deg, f = 0.1: stress response periodic but not sinusoidal, out of phase with the base",
     ["f = 0.1: stress response"]),
]


FINDING_COLUMNS = ("angle", "finding", "measured", "criterion", "verdict")


def campaign_findings(a, scatter):
    """The findings of the campaign's runs as findings.csv's rows (dicts by its columns),
    computed here by the code of workflow/findings.py with the report's window scatter: a
    findings.csv written before the runs went on cannot make the report stale."""
    return [dict(zip(FINDING_COLUMNS, row)) for row in findings_of(a.scene_dir, a, scatter).rows]


def matching(rows, angle, prefixes):
    return [r for r in rows or [] if r["angle"] == angle and any(r["finding"].startswith(p) for p in prefixes)]


def figure_section(a, findings, figdir, rel_figdir):
    """Each of the study's figures beside ours (copied into figdir), with its findings:
    (lines, the names of the figures written, for remove_stale_figures)."""
    lines = ["## The study's figures against ours", ""]
    written = set()
    for fig, angle, freq, name, statement, prefixes in FIGURES:
        src_dir = (os.path.join(a.scene_dir, f"theta{angle}") if freq is None
                   else case_dir(a.scene_dir, angle, freq, a.gamma, a.nphase))
        src = os.path.join(src_dir, name)
        case = f"{angle} deg" + (f", f = {freq}" if freq else ", all f")
        lines.append(f"### Figure {fig} ({case})")
        lines.append("")
        lines.append(f"Study: {statement}.")
        lines.append("")
        if os.path.exists(src):
            target = f"fig{fig.split()[0]}-{angle}-{os.path.basename(name)}"
            shutil.copyfile(src, os.path.join(figdir, target))
            written.add(target)
            lines.append(f"![figure {fig}]({rel_figdir}/{target})")
        else:
            lines.append(f"Ours: {figure_missing(a, angle, freq)} (no `{os.path.relpath(src, a.scene_dir)}`).")
        lines.append("")
        rows = matching(findings, angle, prefixes)
        if rows:
            lines += ["| finding | measured | criterion | verdict |", "|---|---|---|---|"]
            lines += [f"| {cell(r['finding'])} | {cell(r['measured'])} | {cell(r['criterion'])} | "
                      f"{r['verdict']} |" for r in rows]
            lines.append("")
    return lines, written


def figure_missing(a, angle, freq):
    """Why a figure of the study has no counterpart yet: its case(s) have not finished,
    or they have and the figure was not plotted."""
    freqs = a.freqs.split() if freq is None else [freq]
    running = [f for f in freqs if stage_summary(case_dir(a.scene_dir, angle, f, a.gamma, a.nphase)) is None]
    if not running:
        return "not plotted yet (`make plots`)" if freq else "not plotted yet (`make plots-angle`)"
    return "the case has not finished" if freq else f"not every case has finished (f = {', '.join(running)})"


def remove_stale_figures(figdir, written):
    """The figures of an earlier report whose run is gone (a case being run again): removed
    once the new report is written, not left to be mistaken for the present one."""
    for stale in glob.glob(os.path.join(figdir, "fig*.png")):
        if os.path.basename(stale) not in written:
            os.remove(stale)


def findings_section(a, findings):
    lines = ["## Findings (docs/definitions.md, the study's statements as tests)", "",
             "SPEC.md 8 states the findings for the vibrated cases in general (19 degrees: every f <= 1; "
             "24 degrees: f <= 0.2). The study shows the 19 degree phase findings (velocity, network, "
             "stresses, balance) and the 24 degree compression, binary collisions and stress phase at "
             "f = 0.1 only: a row at another frequency tests SPEC 8's reading, not a statement the study made."
             + rejected_windows(a), ""]
    lines += ["| angle | finding | measured | criterion | verdict |", "|---|---|---|---|---|"]
    lines += [f"| {r['angle']} | {cell(r['finding'])} | {cell(r['measured'])} | "
              f"{cell(r['criterion'])} | {r['verdict']} |" for r in findings]
    verdicts = {}
    for r in findings:
        verdicts[r["verdict"]] = verdicts.get(r["verdict"], 0) + 1
    lines += ["", ", ".join(f"{n} {v}" for v, n in sorted(verdicts.items())) + ".", ""]
    return lines


def steady_tolerance(scene, theta):
    """The scene's tolerance of chutepost steady's equivalence test at this angle
    (steady_rel_tol, per angle where the scene says so; 0: none), for the reference
    campaign."""
    return test_in_force(scene, "reference", theta)["rel_tol"]


def current_test_cell(got, rel_tol):
    """Whether the window a case was judged on passes the steady test in force (a case
    run before the test became an equivalence test was judged by the earlier one), and
    which series passed by being at rest."""
    failing = window_check(got["verdict"], rel_tol)
    if failing is None:
        return "no equivalence test (tolerance 0)"
    if failing:
        return "fails: " + "; ".join(failure(*f) for f in failing)
    resting = [n for n, t in sorted(got["verdict"].get("tests", {}).items()) if t.get("at_rest")]
    return f"passes (tolerance {rel_tol:.2%}" + (f"; at rest: {', '.join(resting)})" if resting else ")")


def rejected_windows(a):
    """' The rows of CASE rest on a window ... rejects ...' for every case of the campaign
    whose profiles averaged over a window the steady test in force fails, or '': a reader
    of a finding sees that its case is steady by an older criterion only. Such a window
    is either the one a case judged by the earlier test was sampled from, or, for a case
    judged again on its kept series (workflow/rejudge_steady.py), the earlier start its
    profiles still average from (with how much that start moves the mean surface velocity)."""
    cases = []
    for theta in a.thetas.split():
        rel_tol = steady_tolerance(a.scene, theta)
        for f in a.freqs.split():
            d = case_dir(a.scene_dir, theta, f, a.gamma, a.nphase)
            got, early = approach(d), early_sample(d)
            failing = window_check(got["verdict"], rel_tol) if got and got["steady"] else None
            if failing:
                cases.append(f"{theta} deg, f = {f} ({'; '.join(failure(*x) for x in failing)})")
            elif early:
                cases.append(f"{theta} deg, f = {f} ({early_text(d, early, rel_tol)})")
    if not cases:
        return ""
    return (" The rows of " + ", ".join(cases) + " rest on a sample window that the steady test in force "
            "rejects (the approach table above); their verdicts are firm only as far as that drift "
            "leaves them.")


def early_text(stage_dir, early, rel_tol):
    """A sample begun before the steady start: where, the earlier verdict's failures of
    that window by the test in force (steady-earlier.json), and the mean's shift."""
    earlier = load_json(os.path.join(stage_dir, "steady-earlier.json"))
    failing = window_check(earlier, rel_tol) if earlier else None
    shift = (f"; the mean surface velocity from the steady start differs from the sample's by "
             f"{early['shift']:+.2%}") if early["shift"] is not None else ""
    return (f"sampled from {early['first']:.4g} t0, steady by the test in force from {early['steady_from']:.4g} t0"
            + (f"; the sampled window by steady-earlier.json: {'; '.join(failure(*x) for x in failing)}"
               if failing else "") + shift)


def failure(name, change, se, tol):
    """One series that fails the equivalence test, and why: its change beyond the
    tolerance, or its SE too large to resolve it (or either not known)."""
    if change is None or se is None:
        return f"{name} (its change or that change's SE not known)"
    why = [w for w, bad in (("change above", abs(change) > tol), ("SE above", se > tol)) if bad]
    return f"{name} {change:+.2%} +/- {se:.2%} ({' and '.join(why)} the tolerance {tol:.2%})"


def drift_cell(got):
    """The tested window's drift of u_mean and u_surface, each +/- its SE or "at rest" (a
    relative change of a mean near 0 is noise over noise), and where the window begins."""
    parts = []
    for name in ("u_mean", "u_surface"):
        d = got["drifts"].get(name)
        if isinstance(d, str):
            parts.append(f"{name} {d}")
        elif d is not None:
            parts.append(f"{name} {d[0]:+.2%}" + (f" +/- {d[1]:.2%}" if d[1] is not None else ""))
    return "; ".join(parts) + window_text(got)


def window_text(got):
    """Where the tested window lies, how many blocks it holds, and its halves' means (what
    a drift sums up: the blocks shown beside it are single blocks about every 100 t0)."""
    start, end, n = got["window_from"], got.get("window_end"), got.get("window_blocks")
    if start is None:
        return ""
    blocks = f", {n} blocks of {got['block_time']:g} t0" if n and got.get("block_time") else ""
    last = f" (the last at {end:.4g} t0)" if end is not None else ""
    halves = "; ".join(f"{name} {lo:.4g} then {hi:.4g}" for name, (lo, hi) in got.get("halves", {}).items())
    return f" (window from {start:.4g} t0{blocks}{last}" + (f"; means of its halves: {halves}" if halves else "") + ")"


def approach_section(a):
    """How each vibrated case of the reference campaign approached its steady state:
    the mean and surface velocity of chutepost steady's blocks against its NV control's."""
    lines = ["## Approach to the steady state", "",
             "Mean velocity of the flow particles, (g d)^1/2, per block of the vibrated run (chutepost "
             "steady's series, steady.csv) about every 100 t0, beside the NV control's (the thermo mean "
             "of its checked window, flow-check.json), and the surface velocity of the same blocks (chutepost "
             "steady's: mean u_x of the flow particles within 2 d of the free surface, not the top bin of "
             "the headline table); the signed drift of u_mean and of u_surface over the last window tested, +/- its SE, "
             "the verdict, and whether that window passes the steady test in force (chutepost steady's "
             "equivalence test: every series at rest, each block's velocities below 1e-3 (g d)^1/2 and "
             "kinetic energy below 1e-5 m g d, or its change over the window and that change's SE, "
             "widened for the blocks' autocorrelation, within the scene's tolerance, twice that for the "
             "kinetic energy, at most 0.5 % for BVF; a case judged by the earlier test, a slope within "
             "2.5 SE or a change below the tolerance, is checked on its steady.json's numbers). A drift's SE is "
             "that of the straight line's change over the whole window, about sqrt(12) times the SE of the "
             "window's mean for independent blocks: a window can be too short to resolve a 10 % change while "
             "its mean is known to a few per cent.", "",
             "| case | NV u_mean | u_mean at t (t0) | u_surface at t | drift over the tested window | verdict "
             "| the window by the test in force |",
             "|---|---|---|---|---|---|---|"]
    for theta in a.thetas.split():
        check = load_json(os.path.join(flow_dir(a.scene_dir, theta), "flow-check.json")) or {}
        u_nv = check.get("thermo", {}).get("u_x", {}).get("mean")
        rel_tol = steady_tolerance(a.scene, theta)
        for f in a.freqs.split():
            d = case_dir(a.scene_dir, theta, f, a.gamma, a.nphase)
            got = approach(d)
            nv = f"{u_nv:.4g}" if u_nv is not None else "not checked"
            if got is None:
                ran = stage_summary(d) is not None
                lines.append(f"| {theta} deg, f = {f} | {nv} | "
                             + ("no steady test (a fixed number of cycles)" if ran else not_finished(d)) + " | | | | |")
                continue
            series = ", ".join(f"{u:.4g} ({t:.4g})" for t, u, _ in got["series"])
            surface = ", ".join(f"{us:.4g}" for _, _, us in got["series"])
            drift = drift_cell(got)
            record = stopped(d)  # steady or not: a case stopped at its MAX_TIME says so
            verdict = "; ".join(x for x in (f"steady from {got['window_from']:.4g} t0" if got["steady"] else "",
                                            stopped_text(record) if record else "") if x) or "not steady yet"
            early = early_sample(d)
            sampled = (f"; the profiles average from {early['first']:.4g} t0, {early['early']:.4g} t0 earlier: "
                       "a window it does not pass" if early else "")
            lines.append(f"| {theta} deg, f = {f} | {nv} | {series} | {surface} | {drift} | {verdict} "
                         f"| {current_test_cell(got, rel_tol)}{sampled} |")
    return lines + [""]


def runs_section(a, scene_dir, title, nv_checks=True):
    """Per case of one campaign (scene_dir): how it started, how long it ran, whether
    steady, its cost; and its NV controls' flow checks (nv_checks: the reference's are
    beside the study's statements instead)."""
    lines = [f"## {title}", "",
             "Wall time and atom-steps are LIGGGHTS' loop times and step counts summed over "
             "every log of the stage (all attempts); t0 run is the stage's final step times dt.",
             "", "| case | stage | start (vibrated: the state it started from; the cycles it ran) | t0 run | steady | wall time (h) | atom-steps |",
             "|---|---|---|---|---|---|---|"]
    stages = [("base", os.path.join(scene_dir, "base")), ("bed", os.path.join(scene_dir, "bed"))]
    for theta in a.thetas.split():
        stages += [(f"{theta} deg, NV control", flow_dir(scene_dir, theta))]
        stages += [(f"{theta} deg, f = {f}", case_dir(scene_dir, theta, f, a.gamma, a.nphase))
                   for f in a.freqs.split()]
        # cases run again at another phase resolution: part of the campaign's cost
        stages += [(f"{theta} deg, f = {f} ({n} phases)", d) for f, n, d in other_resolutions(a, scene_dir, theta)]
    total_wall = total_as = 0.0
    unknown = []
    for label, d in stages:
        line, wall, atom_steps, finished = run_row(label, d)
        lines.append(line)
        total_wall += wall
        total_as += atom_steps
        if finished and wall == 0:
            unknown.append(label)
    lines += ["", f"All stages: {total_wall / 3600:.3g} h of LIGGGHTS loop time, {total_as:.3g} atom-steps "
              "(unfinished stages as far as they ran)"
              + (f"; cost unknown (no LIGGGHTS logs kept): {', '.join(unknown)}." if unknown else "."), ""]
    checks = [(theta, nv_control(flow_dir(scene_dir, theta))) for theta in a.thetas.split()] if nv_checks else []
    return lines + [f"- {theta} deg NV control: {state}." for theta, state in checks if state] + [""]


def other_resolutions(a, scene_dir, theta):
    """(f, phase bins, stage) of the cases at theta run again at another phase resolution
    (NPHASE=40 VIB_FROM=F-n8) than the campaign's a.nphase."""
    out = []
    for f in a.freqs.split():
        own = case_dir(scene_dir, theta, f, a.gamma, a.nphase)
        for d in sorted(glob.glob(case_dir(scene_dir, theta, f, a.gamma, "*"))):
            if d != own:
                out.append((f, os.path.basename(os.path.dirname(d)).rsplit("-n", 1)[-1], d))
    return out


def run_row(label, d):
    """A run table's row of one stage folder, its loop time and atom-steps (so far, when
    it has not finished) and whether it has finished."""
    s = stage_summary(d)
    if s is None:
        meta = load_json(os.path.join(d, "meta.json"))
        spent = costs(d, meta) if meta else None
        line = (f"| {label} | {os.path.basename(d)} | {not_finished(d)} | | | "
                + (f"{spent['wall_s'] / 3600:.3g} so far | {spent['atom_steps']:.3g} so far |" if spent else " | |"))
        return line, (spent or {}).get("wall_s", 0.0), (spent or {}).get("atom_steps", 0.0), False
    meta = s["meta"]
    start = (f"from {s['start']}; {meta['final_step'] // meta['vibration']['period_steps']} cycles run"
             if meta["stage"] == "vibrate" else s["start"])
    ran = f"{s['ran_t0']:.4g}" if s["ran_t0"] else ""
    wall = f"{s['wall_s'] / 3600:.3g}" if s["wall_s"] else "no logs"
    atom_steps = f"{s['atom_steps']:.3g}" if s["wall_s"] else "unknown"
    return (f"| {label} | {meta['stage']} | {start} | {ran} | {s['steady']} | {wall} | {atom_steps} |",
            s["wall_s"], s["atom_steps"], True)


# The study's headline statements (its abstract and conclusions) and the finding rows
# (angle, prefix) that test each.
HEADLINES = [
    ("19 deg is static without vibration", "19", "NV: the bed is static"),
    ("19 deg flows under vibration at f <= 1", "19", "vibrated at f <= 1 the bed flows"),
    ("19 deg: slower as f rises", "19", "faster as f falls"),
    ("19 deg: nearly static at f = 10", "19", "at f = 10 nearly static"),
    ("19 deg: vibration reduces the normal load, stresses respond in phase (abstract, conclusions)", "19",
     "f = 0.1: stresses scale"),
    ("24 deg: BVF about 0.57", "24", "NV: bulk volume fraction"),
    ("24 deg: a Bagnold profile", "24", "NV: Bagnold"),
    ("24 deg, f = 0.1: the free surface velocity increased by up to 15 %", "24", "f = 0.1: surface velocity"),
    ("24 deg, f = 0.2: (SPEC 8 extends the study's f = 0.1 rise of up to 15 % to f <= 0.2)", "24",
     "f = 0.2: surface velocity"),
    ("24 deg: vibration reduces the solid volume fraction (abstract), at f = 0.1", "24",
     "f = 0.1: phi lower than NV over the cycle"),
    ("24 deg: (the same at f = 0.2)", "24", "f = 0.2: phi lower than NV over the cycle"),
    ("24 deg, f = 0.1: phi lower than without vibration except at the peak around 3T/4 (section 4.3)", "24",
     "f = 0.1: phi lower than NV except"),
    ("24 deg: (the same at f = 0.2)", "24", "f = 0.2: phi lower than NV except"),
    ("24 deg: stresses respond out of phase (conclusions), at f = 0.1", "24", "f = 0.1: stress response out"),
    ("24 deg: only f = 0.2 and 0.1 change the mobility (Fig. 3b; SPEC 8: f = 1, 10 change little)", "24",
     "f = 1: surface velocity"),
    ("24 deg: only f = 0.2 and 0.1 change the mobility (Fig. 3b; SPEC 8: f = 1, 10 change little)", "24",
     "f = 10: surface velocity"),
    ("24 deg: a lower frequency has a greater effect (abstract)", "24", "the vibration's effect grows"),
    ("19 deg, f = 0.1: C/D about 0.5 at T/4 and 1.5 at 3T/4 (section 4.2, Fig. 7)", "19",
     "f = 0.1: tangential balance"),
]


# Statements of the study's section 4 and conclusions that no finding tests (the figures
# beside which a reader can judge them, where we have one), so that the findings table is
# not read as all the study says.
UNTESTED = [
    ("19 deg, f = 0.1: velocity profiles S-shaped at T/4 and T/2, roughly downward parabolic at 0 and 3T/4",
     "Fig. 4a; ours: Figure 4 below"),
    ("19 deg, f = 0.1: the normal stresses at T and T/2 about the static ones", "Fig. 6a; ours: Figure 6; "
     "the stress finding tests T/4 and 3T/4 only"),
    ("19 deg, f = 0.1: the strongest and weakest force networks where the stresses are largest and smallest "
     "(3T/4, T/2)", "Figs 5, 6; ours: Figures 5, 6"),
    ("19 deg: sections of negative slope in the flow curves, suggesting flow instability", "Fig. 8; ours: Figure 8"),
    ("19 deg: the stress ratio kept by a microstructure whose anisotropy stays close to quasi-static flow's",
     "conclusions; network.csv holds the fabric and its anisotropy per phase, untested"),
    ("24 deg, f = 0.1: velocity profiles alike at every phase", "Fig. 9a; ours: Figure 9"),
    ("24 deg, f = 0.1: phi about constant with height but near the base and the surface, decreasing with "
     "height at T/2", "Fig. 9b; ours: Figure 9"),
    ("24 deg: the stresses keep the 2nd-power scaling with the shear rate though off the master curve",
     "Fig. 8; ours: Figure 8 (24 deg)"),
    ("24 deg: the stress profiles stay largely linear (constant accelerations)", "Fig. 11; ours: Figure 11"),
    ("the study ran more than 6 x 10^7 steps (6000 t0 at its dt of 1e-4 t0) to a dynamic steady state",
     "section 3; ours ran until our steady test passed and sampled from there: the runs table above"),
]


def untested_section():
    return (["## The study's statements not tested here", "",
             "What the study says in its sections 3 to 5 that no finding below turns into a test (not a "
             "complete list):", ""]
            + [f"- {statement} ({where})." for statement, where in UNTESTED] + [""])


def statements_section(a, findings):
    """The study's headline statements, each beside our number and the verdict."""
    lines = ["## The study's headline statements against ours", "",
             "| the study | finding (ours) | measured | verdict |", "|---|---|---|---|"]
    for statement, angle, prefix in HEADLINES:
        rows = matching(findings, angle, [prefix])
        if not rows:
            lines.append(f"| {statement} | {prefix} | not measured yet | |")
        for r in rows:
            lines.append(f"| {statement} | {cell(r['finding'])} | {cell(r['measured'])} | {r['verdict']} |")
    lines += ["", verdict_tally(findings)]
    for theta in a.thetas.split():
        state = nv_control(flow_dir(a.scene_dir, theta))
        lines.append(f"- {theta} deg NV control: " + (state or not_finished(flow_dir(a.scene_dir, theta))) + ".")
    static_rows = [r for t in a.thetas.split() for r in matching(findings, t, ["NV: the bed is static"])]
    for r in static_rows:
        if r["verdict"] == "not consistent":
            # SPEC 2 starts these cases from a settled static bed, which this packing did
            # not reach: cases started from the NV state (vib_from nv) start from the creep
            ran = stage_summary(flow_dir(a.scene_dir, r["angle"]))
            within = f" within its {ran['ran_t0']:.4g} t0 NV control" if ran else ""
            lines.append(f"- The {r['angle']} deg bed did not come to rest without vibration{within}, so its "
                         "vibrated cases started from the NV state start from a slowly creeping bed, not "
                         "from the static bed of the study's protocol; the NV control is that creep.")
    return lines + [""]


def extends(statement):
    """A headline row that states SPEC 8's extension of the study (its "(the same at f =
    0.2)", "(SPEC 8 extends ...)"), not a statement the study made."""
    return ": (" in statement


def verdict_tally(findings):
    """One line: the verdicts of the rows above, the study's own statements apart from
    SPEC 8's extensions of them, so that a count cited is the study's."""
    groups = {True: {}, False: {}}
    for statement, angle, prefix in HEADLINES:
        for r in matching(findings, angle, [prefix]):
            tally = groups[extends(statement)]
            tally[r["verdict"]] = tally.get(r["verdict"], 0) + 1
    text = lambda t: ", ".join(f"{t[v]} {v}" for v in VERDICTS if v in t) or "none measured"  # noqa: E731
    return (f"The study's own statements above: {text(groups[False])}; SPEC 8's extensions of them "
            f"(rows in brackets): {text(groups[True])}.")


def headline_section(a, scatter):
    """Surface velocity at T/2 (the phase of the study's Fig. 3) and over the cycle per
    case against NV, and the bulk volume fraction over the cycle against NV's, from each
    case's bulk.csv; velocity SEs widened by the window-to-window scatter (None: the
    blocks' only)."""
    lines = ["## Headline numbers", "",
             "u_surface (u_x, (g d)^1/2, of the highest depth bin whose phi is above half the bed's 75th "
             "percentile: docs/chutepost.md) at T/2 (phase bin nphase/2 of bulk.csv, the phase of the study's "
             "Fig. 3) and its mean over the phase bins, each against the NV control's (no ratio over an NV "
             f"bed at rest, u_surface below {STATIC_SPEED:g}); the bulk volume fraction "
             "(chutepost profiles, bulk.csv) as the mean over the phase bins with its lowest and highest phase. "
             + note(scatter) + " " + LOWER_BOUND_NOTE, "",
             "| angle | f | u_surface(T/2) | NV u_surface | ratio at T/2 | ratio of cycle means | "
             "BVF cycle mean (lowest, highest phase) | NV BVF |", "|---|---|---|---|---|---|---|---|"]
    half = int(a.nphase) // 2
    for theta in a.thetas.split():
        nv_dir = flow_dir(a.scene_dir, theta)
        nv = bulk_at(nv_dir, 0)
        for f in a.freqs.split():
            d = case_dir(a.scene_dir, theta, f, a.gamma, a.nphase)
            b = bulk_at(d, half)
            if b is None or nv is None:
                missing = d if b is None else nv_dir
                lines.append(f"| {theta} | {f} | {'' if b is None else 'NV control: '}{not_finished(missing)} "
                             "| | | | | |")
                continue
            lines.append(f"| {theta} | {f} | " + " | ".join(headline_cells(scatter, d, b, nv_dir, nv)) + " |")
    return lines + [""]


def headline_cells(scatter, d, b, nv_dir, nv):
    """The headline row's cells of one case (d, its T/2 bulk row b) against its NV control."""
    run, run_nv = Run(d, scatter), Run(nv_dir, scatter)
    u = run.widened(value_of(b, "u_surface"))
    u_nv = run_nv.widened(value_of(nv, "u_surface"))
    if abs(u_nv.v) < STATIC_SPEED:  # over a bed at rest a ratio is noise over noise
        gains = ["n/a (NV at rest)"] * 2
    else:
        gains = [f"{ratio(u, u_nv):.3f}", f"{ratio(run.cycle_mean('u_surface'), u_nv):.3f}"]
    bvf = run.series("BVF")
    lo, hi = min(bvf, key=lambda v: v.v), max(bvf, key=lambda v: v.v)
    return [str(u), str(u_nv), *gains,
            f"{run.cycle_mean('BVF').v:.4f} ({lo.v:.4f}, {hi.v:.4f})", f"{value_of(nv, 'BVF'):.4f}"]


def preset_line(a, runs):
    """What each preset is, as its campaign ran it: contact stiffness and time step (per
    contact time) from the first NV control's meta.json found in its tree."""
    parts = []
    for preset in ["reference"] + [p for p in a.presets.split() if p != "reference"]:
        tree = scene_dir(runs, a.scene, a.mode, preset)
        metas = [load_json(os.path.join(flow_dir(tree, t), "meta.json")) for t in a.thetas.split()]
        meta = next((m for m in metas if m and m.get("derived")), None)
        if meta is None:
            parts.append(f"{preset}: not run")
            continue
        d = meta["derived"]
        parts.append(f"{preset}: kn {d['kn']:g}, dt {d['dt']:.3g} t0 (t_c / {d['contact_time'] / d['dt']:.3g})")
    return ("The presets, as their campaigns ran them (NV control's meta.json; restitution, friction "
            "and kt/kn are the study's in every one): " + "; ".join(parts) + ".")


def presets_section(a, scatter):
    """Each accuracy preset's campaign against the reference, case by case, and its cost
    (the campaigns RUNS/<scene>-<mode>-<preset>/ beside the reference's scene folder)."""
    runs = os.path.dirname(os.path.abspath(a.scene_dir))
    lines = ["## Accuracy presets against the reference", "",
             "Each preset's case against the reference preset's same case (differences with "
             "the combined standard error in brackets, profiles in rms; t_sound / T: the time "
             "sound needs to cross the bed, H / (d sqrt(kn / m)), over the period).", ""]
    lines += [preset_line(a, runs), ""]
    cases = " ".join(f"{t}:{f}" for t in a.thetas.split() for f in ["0"] + a.freqs.split())
    opts = argparse.Namespace(runs=runs, scene=a.scene, mode=a.mode, presets=a.presets, cases=cases,
                              gamma=a.gamma, nphase=a.nphase, window_scatter=a.window_scatter,
                              cores=a.cores)
    lines += table(opts) + [""] + fast_path.lines(opts, scatter)
    for preset in a.presets.split():
        d = scene_dir(runs, a.scene, a.mode, preset)
        if os.path.isdir(d):
            lines += runs_section(a, d, f"Runs and their cost ({preset} preset)")
        else:
            lines += [f"The {preset} campaign has not been run (no `{os.path.relpath(d, runs)}`).", ""]
    return lines


def bulk_balance(stage_dir):
    """Per phase bin (phase, A/B, A/B_force, C/D or None) as Values from a stage's bulk.csv
    (chutepost profiles: sums over the bulk, errors from the cycles; C/D where it has it);
    None without them."""
    rows = read_rows(os.path.join(stage_dir, "bulk.csv"))
    if not rows or "A_over_B" not in rows[0]:
        return None
    return [(r["phase"], value_of(r, "A_over_B"), value_of(r, "A_over_B_force"),
             value_of(r, "C_over_D") if "C_over_D" in r else None) for r in rows]


def whole_cycles(stage_dir):
    """The whole cycles a stage's bulk errors come from (bulk-cycle.csv), or '?'."""
    rows = read_rows(os.path.join(stage_dir, "bulk-cycle.csv"))
    return f"{rows[0]['cycles']:g}" if rows else "?"


def resolution_section(a):
    """The momentum balance of a case run again with more phase bins (a diagnostic, e.g.
    NPHASE=40) beside the campaign's: A/B with a_z the phase derivative of u_z against A/B
    with a_z from the forces, and the tangential C/D, at the campaign's phases and over all
    of its own. Whether 8 phases resolve the bed's acceleration (the study's Fig. 7) is
    told by the data; whether the two runs sampled the same state, by the quantities the
    binning cannot change (same_state)."""
    found = []
    for theta in a.thetas.split():
        for f, _, other in other_resolutions(a, a.scene_dir, theta):
            base = case_dir(a.scene_dir, theta, f, a.gamma, a.nphase)
            coarse = bulk_balance(base)
            fine = bulk_balance(other) if coarse else None
            if fine:
                found.append((theta, f, base, other, coarse, fine))
    if not found:
        return []
    lines = ["## Phase resolution of the momentum balance", "",
             "A case run again with more phase bins beside the campaign's: A/B (sums over the bulk, "
             "bulk.csv) with a_z the phase derivative of u_z, and with a_z from the particles' forces, "
             "at the campaign's phases (the finer run's bin at the same phase) and the range over all "
             "of the finer run's bins; the errors come from the whole cycles each run dumped (fewer "
             "than about 20 give an error uncertain by tens of percent). " + LOWER_BOUND_NOTE, "",
             "| case | phase | A/B, " + f"{a.nphase} phases" + " | A/B, finer | A/B_force, finer | C/D, "
             + f"{a.nphase} phases (a snapshot: the binning cannot change it)" + " | C/D, finer |",
             "|---|---|---|---|---|---|---|"]
    for theta, f, base, other, coarse, fine in found:
        n = len(fine)
        label = (f"{theta} deg, f = {f} ({a.nphase} phases: {whole_cycles(base)} cycles; {n} phases: "
                 f"{whole_cycles(other)} cycles, `{os.path.relpath(other, a.scene_dir)}`)")
        for k_coarse, k in shared_bins(coarse, n):
            phase, ab, _, cd = coarse[k_coarse]
            lines.append(f"| {label} | {phase:g} | {ab} | {fine[k][1]} | {fine[k][2]} | {cd or ''} | "
                         f"{fine[k][3] or ''} |")
            label = ""
        lo = min(fine, key=lambda r: r[1].v)
        hi = max(fine, key=lambda r: r[1].v)
        cds = [(r[3].v, r[0]) for r in fine if r[3] is not None]
        lines.append(f"| | all {n} | | {lo[1].v:.3g} (at {lo[0]:g}) to {hi[1].v:.3g} (at {hi[0]:g}) | "
                     f"{min(r[2].v for r in fine):.4g} to {max(r[2].v for r in fine):.4g} | | "
                     + ("{:.3g} (at {:g}) to {:.3g} (at {:g})".format(*min(cds), *max(cds)) if cds else "") + " |")
    return lines + [""] + same_state(a, found)


def shared_bins(coarse, n):
    """(campaign's bin, finer run's bin) of every campaign phase that the finer run's n
    bins hold too (n a multiple of the campaign's: all of them)."""
    pairs = []
    for k_coarse, row in enumerate(coarse):
        k = round(row[0] * n)
        if abs(k / n - row[0]) < 1e-9:
            pairs.append((k_coarse, k))
    return pairs


# bulk.csv's quantities the binning cannot change: phase-locked snapshots at the phase
# itself, with no phase derivative (D = rho phi g sin theta)
SNAPSHOTS = ("u_surface", "BVF", "BNS", "C_over_D")


def same_state(a, found):
    """Whether the campaign's run and the finer one sampled the same state: the dumps are
    phase-locked snapshots at the phases themselves, so at a shared phase only A/B (a_z the
    phase derivative) can depend on the binning; every snapshot quantity differs only by
    sampling. chi^2 / n of their differences in combined SEs well above 1 says the runs
    sampled different states (another window of a bed still changing: the finer run
    continues the campaign's from its end), and that the A/B columns above mix the
    resolution with it."""
    lines = ["Whether the two runs sampled the same state: at the shared phases the quantities the "
             "binning cannot change (phase-locked snapshots without a phase derivative), their "
             "differences, campaign minus finer, in combined SEs; chi^2 / n about 1 for one state "
             "sampled twice, well above 1 for different states (the finer run continues the "
             "campaign's from its end: another window of a bed that may still change), and then the "
             "A/B columns above mix the resolution with that difference. " + LOWER_BOUND_NOTE, "",
             "| case | quantity | chi^2 / n | differences (SE) |", "|---|---|---|---|"]
    for theta, f, base, other, coarse, _ in found:
        rows = [read_rows(os.path.join(d, "bulk.csv")) for d in (base, other)]
        label = f"{theta} deg, f = {f}"
        for name in SNAPSHOTS:
            if not all(name in r[0] for r in rows):
                continue
            zs, lower = [], False
            for k_coarse, k in shared_bins(coarse, len(rows[1])):
                x, y = value_of(rows[0][k_coarse], name), value_of(rows[1][k], name)
                se = math.hypot(x.se, y.se)
                if math.isfinite(se) and se > 0:
                    zs.append((x.v - y.v) / se)
                    lower = lower or x.lower_bound or y.lower_bound
            if zs:
                chi2 = sum(z * z for z in zs) / len(zs)
                lines.append(f"| {label} | {name} | {'at most ' if lower else ''}{chi2:.3g} (n = {len(zs)}) | "
                             + ", ".join(f"{z:+.1f}" for z in zs) + " |")
                label = ""
    return lines + [""] + [cycle_mean_verdict(theta, f, base, other) for theta, f, base, other, _, _ in found] + [""]


def cycle_mean_verdict(theta, f, base, other):
    """One line: the two runs' cycle means (bulk-cycle.csv) of u_surface and BVF and their
    difference in combined SEs, and whether they sampled the same state (every cycle-mean
    difference within 2 SE; the phases' differences above move together, so the cycle
    mean, not their chi^2 alone, is the test of one shift)."""
    means = [Run(d) for d in (base, other)]
    if any(m.cycle is None for m in means):
        return f"- {theta} deg, f = {f}: no cycle means (bulk-cycle.csv) to compare."
    parts, apart = [], False
    for name in ("u_surface", "BVF"):
        x, y = (m.cycle_mean(name) for m in means)
        se = math.hypot(x.se, y.se)
        z = (x.v - y.v) / se if se > 0 else math.inf
        apart = apart or abs(z) > 2
        parts.append(f"{name} {x} / {y} ({'at most ' if x.lower_bound or y.lower_bound else ''}{z:+.1f} SE)")
    verdict = ("different states: the finer run's window is another sample of a bed that wanders, and "
               "the A/B columns' differences mix the binning with that" if apart else
               "the same state within 2 SE: the A/B columns differ by the binning")
    return f"- {theta} deg, f = {f}, cycle means, campaign / finer: " + "; ".join(parts) + f": {verdict}."


def other_start_section(a, scatter):
    """The same stages run from another start (a scene directory laid out as the
    campaign's, a.other_start: e.g. cases vibrated from a still-creeping NV bed before the
    NV control was run on to rest) beside the campaign's: what each started from and ran,
    and its cycle means, with the difference in combined SEs: the start's imprint on a
    result (none expected of a steady state that forgets its start)."""
    if not getattr(a, "other_start", None):
        return []
    label = a.other_start_label
    lines = [f"## The same stages from another start: {label}", "",
             f"The campaign's stages beside those of `{a.other_start}` ({label}) (the other's alone "
             "where the campaign's has not finished): "
             "how each started and how long it ran, and the cycle means of bulk-cycle.csv (velocities' "
             "SEs widened by the window scatter as above); in brackets the difference, the campaign's "
             "minus the other's, in combined SEs. " + LOWER_BOUND_NOTE, "",
             "| stage | start and run: campaign / other | u_surface: campaign / other | "
             "u_mean: campaign / other | BVF: campaign / other |", "|---|---|---|---|---|"]
    for theta in a.thetas.split():
        pairs = [(f"{theta} deg, NV control", flow_dir(a.scene_dir, theta), flow_dir(a.other_start, theta))]
        pairs += [(f"{theta} deg, f = {f}", case_dir(a.scene_dir, theta, f, a.gamma, a.nphase),
                   case_dir(a.other_start, theta, f, a.gamma, a.nphase)) for f in a.freqs.split()]
        for name, ours, other in pairs:
            runs = [stage_summary(d) for d in (ours, other)]
            if runs[1] is None:
                continue
            means = [Run(d, scatter) for d in (ours, other)]
            posted = [m.cycle is not None or m.bulk is not None for m in means]
            if not posted[1]:
                lines.append(f"| {name} | {not_finished(other)} (the other's) | | | |")
                continue
            if runs[0] is None or not posted[0]:  # the campaign's still to come
                lines.append(f"| {name} | {not_finished(ours)} / {start_and_run(runs[1])} | "
                             + " | ".join(f"/ {means[1].cycle_mean(q)}" for q in ("u_surface", "u_mean", "BVF"))
                             + " |")
                continue
            cells = [" / ".join(start_and_run(s) for s in runs)]
            for q in ("u_surface", "u_mean", "BVF"):
                cells.append(compared_cell(*(m.cycle_mean(q) for m in means)))
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    if not any(line.startswith("| ") and "deg" in line for line in lines):
        lines.append(f"(no finished stage of `{a.other_start}` at these angles and frequencies)")
    return lines + [""] + verdicts_by_start(a, scatter)


def start_and_run(s):
    """'from rest, 300 t0 run' of a stage summary (a flow's start is rest or its warm start)."""
    return f"from {s['start']}, {s['ran_t0']:.4g} t0 run"


def verdicts_by_start(a, scatter):
    """The findings whose verdict the start decides: each finding of both starts computed
    here alike (the same code and window scatter), measured from both, one consistent and
    the other not; those with an undecided verdict on one side are counted apart."""
    verdicts = [{(t, name): v for t, name, _, _, v in findings_of(d, a, scatter).rows}
                for d in (a.scene_dir, a.other_start)]
    both_measured = [(key, verdicts[0][key], verdicts[1][key]) for key in verdicts[0]
                     if key in verdicts[1] and "not measured" not in (verdicts[0][key], verdicts[1][key])
                     and verdicts[0][key] != verdicts[1][key]]
    decided = [x for x in both_measured if UNDECIDED not in x[1:]]
    undecided = [x for x in both_measured if UNDECIDED in x[1:]]
    tail = ([f"{len(undecided)} more differ only by an undecided verdict on one side (the data of one start "
             "neither show nor exclude the finding): "
             + "; ".join(f"{t} deg {name} (campaign {ours} / other start {other})"
                         for (t, name), ours, other in undecided) + ".", ""]
            if undecided else [])
    if not decided:
        return ["No finding measured from both starts is consistent from one and not from the other.", ""] + tail
    return (["Findings whose verdict depends on the start (consistent from one, not consistent from the other):",
             "", "| angle | finding | campaign | other start |", "|---|---|---|---|"]
            + [f"| {t} | {cell(name)} | {ours} | {other} |" for (t, name), ours, other in decided] + [""] + tail)


def compared_cell(x, y):
    """'x / y (+z SE)' of two Values, z their difference over the combined SE; '(at most
    |z| SE)' where an SE is a lower bound (the count of SEs is then an upper bound)."""
    se = math.hypot(x.se, y.se)
    if not (math.isfinite(se) and se > 0):
        return f"{x} / {y}"
    z = (x.v - y.v) / se
    return f"{x} / {y} " + (f"(at most {abs(z):.1f} SE)" if x.lower_bound or y.lower_bound else f"({z:+.1f} SE)")


def write(a):
    """Write the report and its figures; returns the report's path."""
    figdir = os.path.splitext(a.out)[0]
    os.makedirs(figdir, exist_ok=True)
    rel_figdir = os.path.basename(figdir)
    scatter = choose(a.scene, a.window_scatter)
    findings = campaign_findings(a, scatter)
    lines = ["# Reproduction of the study (generated by workflow/reproduction.py)", "",
             f"Generated by `{a.command}` on {time.strftime('%Y-%m-%d %H:%M')} from the runs in "
             f"`{a.scene_dir}` (angles {a.thetas}; f = {a.freqs}; Gamma = {a.gamma}; "
             f"{a.nphase} phase bins). The study: \"Solid-like and liquid-like granular flows on "
             "inclined surfaces under vibration - implications for earthquake-induced landslides\". "
             "Where our result differs from the study's statement the verdict says so.", ""]
    lines += runs_section(a, a.scene_dir, "Runs and their cost (reference preset)", nv_checks=False)
    lines += approach_section(a)
    lines += statements_section(a, findings)
    lines += untested_section()
    lines += headline_section(a, scatter)
    lines += presets_section(a, scatter)
    figure_lines, figures_written = figure_section(a, findings, figdir, rel_figdir)
    lines += figure_lines
    lines += resolution_section(a)
    lines += other_start_section(a, scatter)
    lines += findings_section(a, findings)
    write_atomic(a.out, "\n".join(lines) + "\n")
    remove_stale_figures(figdir, figures_written)
    return a.out
