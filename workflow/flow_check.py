#!/usr/bin/env python3
"""Is a finished NV flow stage steady over its NV sample window? The criterion of
docs/pipeline.md "Default flow duration", applied to the last nv_sample_time t0:

1. thermo: the straight-line trend of the mean x velocity and of the kinetic energy per
   particle (every thermo row of the window; the slope's standard error from a blocking
   analysis of the residuals, since the flow remembers its state far longer than a
   thermo interval) changes the quantity by less than --u-tol (u_x) or --ke-tol (KE) of
   its mean over the sample window, in a window that resolves that tolerance (the
   change's SE at most the tolerance: a window too noisy for that shows nothing steady, a
   slow creep's drift of 25 +/- 22 %; a drift beyond the tolerance is not steady however
   insignificant; the slope / SE is reported beside it) (a bed
   at rest, u_x below 1e-3 and KE below 1e-5 throughout, is steady as "static", and its
   dumps are tested without their KE, which decays as the last contact vibrations die out); the
   window must hold at least 4 windows of --every t0. A window shorter than the flow's
   memory has no plateau in its blocking analysis: its SE is a lower bound, the report
   says so, and only the drift tolerance can then be trusted;
2. dumps: `chutepost steady --frames-per-block N --rel-tol R` calls the NV frames steady
   (N: about 20 blocks over the window unless given: 10 for the paper scene's 200 frames).

Writes STAGE/flow-check.json and STAGE/flow-check.md (and chutepost's
STAGE/flow-check-steady.csv/.json); exit 0 when both hold, 1 when not (0 with
--no-fail), 2 on bad input.

    python3 workflow/flow_check.py RUNS/paper-particles/theta24/flow [--chutepost PATH]
"""
import argparse
import glob
import json
import os
import subprocess
import sys

from vibrochute.files import load_json, write_atomic
from vibrochute.flow_criterion import KE_TOL, U_TOL, dumps_verdict, thermo_criterion
from vibrochute.layout import ROOT
from vibrochute.thermo import stage_thermo


def dump_criterion(stage_dir, chutepost, frames_per_block, rel_tol):
    """Criterion 2: chutepost steady on the NV dumps; (summary, error text)."""
    out = os.path.join(stage_dir, "flow-check-steady.csv")
    cmd = [chutepost, "steady", "--run", stage_dir, "--frames-per-block", str(frames_per_block),
           "--rel-tol", str(rel_tol), "-o", out]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        return None, f"{' '.join(cmd)} failed (exit {res.returncode}): {res.stderr.strip()}"
    summary = load_json(out[:-4] + ".json")
    if summary is None:
        return None, f"{out[:-4]}.json was not written"
    return {"command": " ".join(cmd), "steady": bool(summary["steady"]),
            "tests": summary.get("tests", {})}, None


def report(stage_dir, result):
    lines = [f"# Flow check: {stage_dir}", "",
             f"Command: `{result['command']}`.",
             f"NV sample window {result['window'][0]:g}-{result['window'][1]:g} t0.", "",
             "| series | thermo rows | slope per t0 | SE inflation (blocking) | slope / SE "
             "| drift over window / mean (SE) | tolerance | steady |",
             "|---|---|---|---|---|---|---|---|"]
    for name, v in result["thermo"].items():
        lines.append(f"| {name} | {v['samples']} | {v['slope']:.3g} | {v['se_inflation']:.2f} | "
                     f"{v['slope_over_se']:+.2f}{'' if v['se_plateau'] else ' (no plateau)'} | "
                     f"{v['relative_drift']:+.2%} ({v.get('relative_drift_se', float('nan')):.2%}) | "
                     f"{v['tolerance']:.2%} | "
                     f"{'static' if v['static'] else 'yes' if v['steady'] else 'no'} |")
    d = result["dumps"]
    dumps = ("steady" if d["steady"] else "at rest (its KE's decay not tested)"
             if dumps_verdict(result["thermo"], d) else "NOT steady")
    lines += ["", f"NV dumps (`{d['command']}`): {dumps}.", "",
              f"Verdict: **{'steady' if result['steady'] else 'NOT steady'}** over the NV sample window."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage_dir")
    p.add_argument("--chutepost", default=os.path.join(ROOT, "build", "postproc", "chutepost"))
    p.add_argument("--every", type=float, help="thermo window, t0 (default nv_sample_time / 20)")
    p.add_argument("--u-tol", type=float, default=U_TOL, help="tolerated drift of u_x / mean")
    p.add_argument("--ke-tol", type=float, default=KE_TOL, help="tolerated drift of KE / mean")
    p.add_argument("--frames-per-block", type=int, default=0,
                   help="for chutepost steady (default: the NV frames / 20, at least 1)")
    p.add_argument("--rel-tol", type=float, default=0.005, help="chutepost steady --rel-tol")
    p.add_argument("--no-fail", action="store_true",
                   help="exit 0 when not steady too (a pipeline step that only reports)")
    a = p.parse_args(argv)
    meta = load_json(os.path.join(a.stage_dir, "meta.json"))
    if not meta or meta.get("stage") != "flow" or meta.get("status") != "done":
        print(f"flow_check: {a.stage_dir}/meta.json: expected a finished flow stage, found "
              f"{'none' if not meta else (meta.get('stage'), meta.get('status'))}", file=sys.stderr)
        return 2
    params = meta["params"]
    t_to = meta["final_step"] * float(meta["dt"])
    t_from = t_to - float(params["nv_sample_time"])
    every = a.every or float(params["nv_sample_time"]) / 20
    verdicts, error = thermo_criterion(stage_thermo(a.stage_dir), t_from, t_to, every, a.u_tol, a.ke_tol)
    if error is None:
        frames = len(glob.glob(os.path.join(a.stage_dir, "dumps", "atoms.*")))
        per_block = a.frames_per_block or max(1, frames // 20)
        dumps, error = dump_criterion(a.stage_dir, a.chutepost, per_block, a.rel_tol)
    if error:
        print(f"flow_check: {a.stage_dir}: {error}", file=sys.stderr)
        return 2
    steady = all(v["steady"] for v in verdicts.values()) and dumps_verdict(verdicts, dumps)
    result = {"stage_dir": os.path.abspath(a.stage_dir), "window": [t_from, t_to], "every": every,
              "thermo": verdicts, "dumps": dumps, "steady": steady,
              "command": "python3 workflow/flow_check.py " + " ".join(argv or sys.argv[1:])}
    write_atomic(os.path.join(a.stage_dir, "flow-check.json"), json.dumps(result, indent=2) + "\n")
    text = report(a.stage_dir, result)
    write_atomic(os.path.join(a.stage_dir, "flow-check.md"), text)
    print(text)
    return 0 if steady or a.no_fail else 1


if __name__ == "__main__":
    sys.exit(main())
