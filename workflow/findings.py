#!/usr/bin/env python3
"""The study's findings (SPEC.md 8), checked one by one against a sweep's outputs.

    python3 workflow/findings.py RUNS/paper-particles --thetas "19 24" --freqs "0.1 0.2 1 10" \\
        [--gamma 0.5] [--nphase 8] [--scene paper] [--window-scatter FILE.json[,...]|none]
    python3 workflow/findings.py RUNS/paper-particles RUNS/paper-particles-seed67867967 ... \\
        --replicas RUNS/paper-particles-replicas.md     (independent replicas side by side)

Writes SCENE_DIR/findings.md and findings.csv: per finding the measured numbers with their
standard errors, the criterion and the verdict (vibrochute.findings says what is read and
how).
--window-scatter: a scene's window-to-window scatter of the velocity
(workflow/window_scatter.py) widens the SEs of the cycle-mean surface velocities the
speed findings compare; by default the scene's own (docs/measured/window-scatter-SCENE.json)
with --scene, else none: the blocks' SEs, too small where the flow wanders more slowly
than a sample window. make findings passes the scene's when it has one.
"""
import argparse
import os
import sys

from vibrochute.findings import findings_of, write_replicas, write_report
from vibrochute.window_scatter import choose, note


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene_dirs", nargs="+", help="one scene directory, or several replicas")
    p.add_argument("--thetas", default="19 24")
    p.add_argument("--freqs", default="0.1 0.2 1 10")
    p.add_argument("--gamma", default="0.5")
    p.add_argument("--nphase", default="8")
    p.add_argument("--replicas", help="with several scene directories: the side-by-side report")
    p.add_argument("--scene", help="the scene's name: its window-to-window scatter by default")
    p.add_argument("--window-scatter", metavar="FILE.json[,FILE.json...]|none",
                   help="window-scatter JSONs (workflow/window_scatter.py), comma-separated: the scene's "
                        "main measurement first, then those at other angles; or none (default: "
                        "the scene's own)")
    a = p.parse_args()
    try:
        scatter = choose(a.scene, a.window_scatter)
    except ValueError as exc:
        sys.exit(f"findings: {exc}")
    for d in a.scene_dirs:
        if not os.path.isdir(d):
            sys.exit(f"findings: {d}: no such scene directory")
    if len(a.scene_dirs) > 1 and not a.replicas:
        sys.exit("findings: several scene directories need --replicas OUT.md")
    opts = (f"--thetas \"{a.thetas}\" --freqs \"{a.freqs}\" --gamma {a.gamma} --nphase {a.nphase}"
            + (f" --scene {a.scene}" if a.scene else "")
            + (f" --window-scatter {a.window_scatter}" if a.window_scatter else ""))
    reports = []
    for d in a.scene_dirs:
        try:
            rep = findings_of(d, a, scatter)
        except ValueError as exc:
            sys.exit(f"findings: {exc}")
        counts = write_report(rep, d, f"python3 workflow/findings.py {d} {opts}", note(scatter))
        print(f"findings: {os.path.join(d, 'findings.md')}: " + ", ".join(f"{n} {v}" for v, n in counts.items()))
        reports.append((d, rep))
    if len(reports) > 1:
        write_replicas(reports, a.replicas,
                       f"python3 workflow/findings.py {' '.join(a.scene_dirs)} {opts} --replicas {a.replicas}")
        print(f"findings: replicas side by side: {a.replicas}")


if __name__ == "__main__":
    main()
