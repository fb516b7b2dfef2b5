#!/usr/bin/env python3
"""Compare the NV profiles of a run with a reference run's (phase bin 0): surface
velocity, mean velocity, bulk volume fraction, and the u_x, phi and sigma_zz profiles,
each difference in units of the combined standard error. Used to check that a
warm-started flow reaches the same state as one from rest, or a preset the reference.

    compare_profiles.py PROFILES.csv REFERENCE.csv --theta T [--label NAME] [--ref-label NAME]
                        [--window-scatter FILE.json [--window T]] [-o OUT.md]

--window-scatter FILE.json: a scene's window-to-window scatter of the mean velocity
(workflow/window_scatter.py measures it, e.g. docs/measured/window-scatter-paper.json),
which the standard errors from blocks inside one window cannot see when the flow wanders
more slowly than the window is long; the velocities' differences (u_surface, u_mean, the
u_x profile) are then also given in units of the SEs widened by it
(vibrochute/window_scatter.py), for sample windows of T t0 (default: the measured one).

Exit 0; 2 on unreadable input. The verdict is stated, not enforced: |z| below 2 for the
scalars and an rms z near 1 for the profiles is "the same within the errors".
"""
import argparse
import os
import sys

from vibrochute.files import write_atomic
from vibrochute.layout import ROOT
from vibrochute.profiles import (bulk_series, mean_ux, phase_rows, profile_difference, read_csv,
                                 scalar_difference)
from vibrochute.window_scatter import load

# what the window-to-window scatter widens: the velocities, as scalars and as a profile
VELOCITY_SCALARS = ("u_surface", "u_mean (mass-weighted)")
VELOCITY_PROFILES = ("ux",)


def compare(a, rows, ref):
    ours = bulk_series(a.chutepost, a.profiles, a.theta)
    theirs = bulk_series(a.chutepost, a.reference, a.theta)
    scalars = {"u_surface": (ours["u_surface"], theirs["u_surface"]),
               "u_mean (mass-weighted)": (mean_ux(rows), mean_ux(ref)),
               "BVF": (ours["BVF"], theirs["BVF"]),
               "BNS": (ours["BNS"], theirs["BNS"])}
    profiles = {name: profile_difference(rows, ref, name) for name in ("ux", "phi", "s_zz")}
    return scalars, profiles


def scatter_cells(scatter, window, name, pair):
    """The blocking SEs relative to the values and the z of the difference with both SEs
    widened by the window scatter: two markdown cells (empty for a quantity it leaves)."""
    if scatter is None:
        return ""
    if name not in VELOCITY_SCALARS:
        return " | |"
    (v, sv), (r, sr) = pair
    wide = scalar_difference((v, scatter.widen(v, sv, window)), (r, scatter.widen(r, sr, window)))[1]
    return f" {sv / abs(v):.3%} / {sr / abs(r):.3%} | {wide:+.2f} |"


def report(a, rows, ref, scalars, profiles):
    scatter = load(a.window_scatter) if a.window_scatter else None
    window = a.window or (scatter.width if scatter else None)
    command = (f"python3 workflow/compare_profiles.py {a.profiles} {a.reference} --label '{a.label}' "
               f"--ref-label '{a.ref_label}' --theta {a.theta:g}"
               + (f" --window-scatter {a.window_scatter}" if a.window_scatter else "")
               + (f" --window {a.window:g}" if a.window else ""))
    lines = [f"# {a.label} against {a.ref_label}", "",
             f"Command: `{command}`. Phase bin 0; u_surface, BVF and BNS from `chutepost balance`; "
             "bins inside both beds (phi > 0.3) for the profiles; z = difference / combined SE"
             + (f"; with the window scatter: velocities' SEs widened by {scatter.describe()}, in quadrature, "
                f"for windows of {window:g} t0." if scatter else "."), "",
             f"| quantity | {a.label} | {a.ref_label} | difference | z |"
             + (" blocking SE / value | z with the window scatter |" if scatter else ""),
             "|---|---|---|---|---|" + ("---|---|" if scatter else "")]
    for name, (v, r) in scalars.items():
        rel, z = scalar_difference(v, r)
        lines.append(f"| {name} | {v[0]:.5g} +/- {v[1]:.2g} | {r[0]:.5g} +/- {r[1]:.2g} | {rel:+.2%} | {z:+.2f} |"
                     + scatter_cells(scatter, window, name, (v, r)))
    lines += ["", "| profile | bins | rms relative difference | rms z | largest abs z |"
              + (" z with the window scatter |" if scatter else ""),
              "|---|---|---|---|---|" + ("---|" if scatter else "")]
    for name, d in profiles.items():
        cell = ""
        if scatter and name in VELOCITY_PROFILES:
            s = scatter.relative_for(window)
            w = profile_difference(rows, ref, name, (s, s))
            cell = f" rms {w['rms_z']:.2f}, largest {w['max_z']:.2f} |"
        elif scatter:
            cell = " |"
        lines.append(f"| {name} | {d['bins']} | {d['rms_rel']:.2%} | {d['rms_z']:.2f} | {d['max_z']:.2f} |" + cell)
    return "\n".join(lines) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("profiles")
    p.add_argument("reference")
    p.add_argument("--label", default="run")
    p.add_argument("--ref-label", default="reference")
    p.add_argument("--theta", type=float, required=True, help="inclination, degrees")
    p.add_argument("--chutepost", default=os.path.join(ROOT, "build", "postproc", "chutepost"))
    p.add_argument("--window-scatter", metavar="FILE.json",
                   help="the scene's window-to-window scatter of the velocity (workflow/window_scatter.py)")
    p.add_argument("--window", type=float, help="the sample windows' length, t0 (default: the measured one)")
    p.add_argument("-o", "--output")
    a = p.parse_args(argv)
    try:
        rows, ref = phase_rows(read_csv(a.profiles)), phase_rows(read_csv(a.reference))
        text = report(a, rows, ref, *compare(a, rows, ref))
    except (OSError, ValueError, KeyError) as exc:
        print(f"compare_profiles: {exc}", file=sys.stderr)
        return 2
    if a.output:
        write_atomic(a.output, text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
