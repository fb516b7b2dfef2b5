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

--pass-every P adds when the flow check's thermo criterion (vibrochute/flow_criterion.py,
its defaults) passes: for windows of --pass-window t0 (default the stage's nv_sample_time)
ending every P t0, applied to the window means of the stage and of --compare alike (a
run whose logs are gone has only its window means), and the scatter of back-to-back
window means from the first passing window on (or from --scatter-from t0).

--until T reads the thermo up to T t0 only: the history of a flow at an earlier
duration, e.g. while it is being continued to a longer one (the NV sample window is
then the nv_sample_time before T).
"""
import argparse
import os
import sys

from vibrochute.files import write_atomic
from vibrochute.flow_history import figure, report
from vibrochute.layout import ROOT
from vibrochute.thermo import stage_thermo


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
    p.add_argument("--pass-every", type=float, help="the thermo criterion at window ends this far apart, t0")
    p.add_argument("--pass-window", type=float, help="its window, t0 (default: the stage's nv_sample_time)")
    p.add_argument("--scatter-from", type=float,
                   help="the window-mean scatter from the window ending here on, t0 (default: the first passing)")
    a = p.parse_args()
    rows = stage_thermo(a.stage_dir, a.until)
    if not rows:
        sys.exit(f"flow_history: no thermo rows in {a.stage_dir}"
                 + (f" up to {a.until:g} t0" if a.until is not None else ""))
    lines, shown = report(a, rows)
    if shown:
        table, constants = shown
        figure(table, a.name, constants, a.fit_from)
    out = os.path.join(ROOT, "docs", "measured", f"flow-history-{a.name}.md")
    write_atomic(out, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
