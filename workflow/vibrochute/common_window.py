"""A preset's case and the reference's compared over the t0 both sampled: each one's
cycle means of u_surface from its kept bulk series (bulk_series.csv, the per-frame series
chutepost steady wrote), over the overlap of the two sampled windows (profiles.json), so
that a difference cannot come from one side sampling earlier or later after its start
than the other (a bed still creeping, or compacting). Shown beside the preset table's
verdict, not part of it: the overlap is shorter than either window."""
import os

from .casedata import Value, widened_value
from .files import load_json
from .profiles import read_csv
from .stagedir import BULK_SERIES
from .stage_report import sampled_window
from .stats import blocking

# An overlap shorter than this many cycles is not compared (a mean of a few cycles of a
# flow that wanders over 200 t0 says little)
MIN_CYCLES = 10


class NoComparison(Exception):
    """Why two cases have no common-window comparison (shown in the table's cell)."""


def vibration_of(stage_dir):
    """(period_steps, nphase, dt) of a vibrated stage's meta.json, or an error naming it."""
    path = os.path.join(stage_dir, "meta.json")
    vib = (load_json(path) or {}).get("vibration") or {}
    try:
        return int(vib["period_steps"]), int(vib["nphase"]), float(vib["dt"])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{path}: expected vibration.period_steps, nphase and dt, numbers, found {vib!r}")


def cycle_means(stage_dir, window, name="u_surface"):
    """Mean of `name` over each dumped cycle whose nphase phase frames all lie inside
    `window` (t0 from the stage's start), in time order."""
    period, nphase, dt = vibration_of(stage_dir)
    path = os.path.join(stage_dir, BULK_SERIES)
    if not os.path.exists(path):
        raise NoComparison(f"no {BULK_SERIES} in {stage_dir}")
    rows = read_csv(path)
    if rows and not {"step", name} <= rows[0].keys():
        raise ValueError(f"{path}: expected the columns step and {name}, found {', '.join(rows[0])}")
    cycles = {}
    for row in rows:
        step = int(row["step"])
        if window[0] - 1e-6 <= step * dt <= window[1] + 1e-6:
            cycles.setdefault(step // period, {})[step % period] = row[name]
    return [sum(v.values()) / nphase for _, v in sorted(cycles.items()) if len(v) == nphase]


def window_mean(stage_dir, window, scatter):
    """The Value of the cycle means inside `window`: SE by blocking (a lower bound
    without a plateau), widened by the window scatter as every window-mean velocity is
    (casedata.widened_value: Run.widened's rule)."""
    means = cycle_means(stage_dir, window)
    if len(means) < MIN_CYCLES:
        raise NoComparison(f"{window[0]:.4g}-{window[1]:.4g} t0: {len(means)} whole cycles in {stage_dir}, "
                           f"fewer than {MIN_CYCLES}")
    b = blocking(means)
    theta = ((load_json(os.path.join(stage_dir, "meta.json")) or {}).get("params") or {}).get("theta")
    theta = float(theta) if theta is not None else None
    return widened_value(scatter.for_angle(theta) if scatter is not None else None, theta,
                         Value(sum(means) / len(means), b.se, not b.plateau), stage_dir, window[1] - window[0])


def compare(preset_dir, ref_dir, scatter):
    """(window, the preset's Value, the reference's) over the overlap of the two sampled
    windows; NoComparison says why there is none."""
    meta_p, meta_r = (load_json(os.path.join(d, "meta.json")) or {} for d in (preset_dir, ref_dir))
    wp, wr = sampled_window(preset_dir, meta_p), sampled_window(ref_dir, meta_r)
    if wp is None or wr is None:
        raise NoComparison("a sampled window not known (profiles.json)")
    window = (max(wp[0], wr[0]), min(wp[1], wr[1]))
    if window[1] <= window[0]:
        raise NoComparison(f"no common window ({wp[0]:.4g}-{wp[1]:.4g} / {wr[0]:.4g}-{wr[1]:.4g} t0)")
    return window, window_mean(preset_dir, window, scatter), window_mean(ref_dir, window, scatter)
