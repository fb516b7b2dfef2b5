#!/usr/bin/env python3
"""The reproduction report from a campaign's runs (workflow/vibrochute/reproduction.py):

    reproduction.py SCENE_DIR [--thetas "19 24"] [--freqs "0.1 0.2 1 10"] [--gamma 0.5]
                    [--nphase 8] [--window-scatter FILE.json[,...]|none] [--cores 2]
                    [--other-start SCENE_DIR [--other-start-label TEXT]] --out docs/reproduction.md

--window-scatter: the scene's window-to-window scatter of the velocity that widens the
velocities' SEs (default: docs/measured/window-scatter-SCENE.json when it exists; none:
the blocks' SEs only; vibrochute/window_scatter.py), for the headline numbers, the presets
and the findings alike (the findings computed here as workflow/findings.py computes them).

--other-start SCENE_DIR [--other-start-label TEXT]: the same stages run from another start
(laid out as SCENE_DIR), their starts and cycle means beside the campaign's.

--cores: the cores of the machine the campaigns ran on, against which the fast path's
3 h target is judged (default 2, the target's machine).

writes OUT and its figures in OUT without .md (docs/reproduction/).
"""
import argparse
import os
import shlex
import sys

from vibrochute import reproduction
from vibrochute.fast_path import TARGET_CORES
from vibrochute.preset_rule import FASTEST_FIRST


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene_dir")
    p.add_argument("--thetas", default="19 24")
    p.add_argument("--freqs", default="0.1 0.2 1 10")
    p.add_argument("--gamma", default="0.5")
    p.add_argument("--nphase", default="8")
    p.add_argument("--scene", required=True, help="the scene's name (SCENE_DIR is RUNS/<scene>-<mode>)")
    p.add_argument("--mode", default="particles")
    p.add_argument("--presets", default=FASTEST_FIRST,
                   help="accuracy presets whose campaigns (beside SCENE_DIR) are compared with it, "
                        "fastest first (the fast path: of the presets valid per case, the plan of least core time)")
    p.add_argument("--window-scatter", metavar="FILE.json[,FILE.json...]|none",
                   help="window-scatter JSONs (workflow/window_scatter.py), comma-separated: the scene's "
                        "main measurement first, then those at other angles; or none (default: "
                        "the scene's own)")
    p.add_argument("--cores", type=int, default=TARGET_CORES,
                   help="cores of the machine the campaigns ran on, for the wall-time target "
                        f"(default {TARGET_CORES}: the target's machine)")
    p.add_argument("--other-start", metavar="SCENE_DIR",
                   help="a scene directory with the same stages run from another start, shown beside "
                        "the campaign's (e.g. cases vibrated from a bed that had not yet come to rest)")
    p.add_argument("--other-start-label", default="another start",
                   help="what the other start was, for the report")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    if a.cores < 1:
        print(f"reproduction: --cores {a.cores}: expected a whole number >= 1", file=sys.stderr)
        return 2
    for d in (a.scene_dir, a.other_start):
        if d is not None and not os.path.isdir(d):
            print(f"reproduction: {d}: no such scene directory", file=sys.stderr)
            return 2
    a.command = "python3 workflow/reproduction.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    try:
        out = reproduction.write(a)
    except (OSError, ValueError) as exc:
        print(f"reproduction: {exc}", file=sys.stderr)
        return 2
    print(f"reproduction: {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
