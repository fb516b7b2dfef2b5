"""A preset's case and the reference's compared over the t0 both sampled: each one's
cycle means of u_surface from its kept bulk series (bulk_series.csv, the per-frame series
chutepost steady wrote), over the overlap of the two sampled windows (profiles.json), so
that a difference cannot come from one side sampling earlier or later after its start
than the other (a bed still creeping, or compacting). Shown beside the preset table's
verdict, not part of it: the overlap is shorter than either window."""
import math
import os

from .files import load_json
from .profiles import read_csv
from .stagedir import BULK_SERIES
from .stage_report import sampled_window
from .stats import blocking

# An overlap shorter than this many cycles is not compared (a mean of a few cycles of a
# flow that wanders over 200 t0 says little)
MIN_CYCLES = 10


def cycle_means(stage_dir, name="u_surface"):
    """[(start time of the cycle, mean of `name` over its phase frames)] of every dumped
    cycle whose nphase frames are all in the bulk series; None without a series."""
    meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    vib = meta.get("vibration")
    path = os.path.join(stage_dir, BULK_SERIES)
    if not vib or not os.path.exists(path):
        return None
    period, nphase, dt = int(vib["period_steps"]), int(vib["nphase"]), float(vib["dt"])
    cycles = {}
    for row in read_csv(path):
        cycles.setdefault(int(row["step"]) // period, []).append(row[name])
    return sorted((c * period * dt, sum(v) / nphase) for c, v in cycles.items() if len(v) == nphase)


def over(stage_dir, window, scatter):
    """(mean, SE, SE a lower bound) of the cycle means starting inside `window` and ending
    in it, the SE by blocking and widened by the window scatter of the stage's angle for
    the window's length; None when fewer than MIN_CYCLES."""
    means = cycle_means(stage_dir)
    meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    if not means:
        return None
    period = 1.0 / float(meta["vibration"]["freq"])
    sel = [v for t, v in means if t >= window[0] - 1e-6 and t + period <= window[1] + 1e-6]
    if len(sel) < MIN_CYCLES:
        return None
    mean, b = sum(sel) / len(sel), blocking(sel)
    if scatter is None:
        return mean, b.se, not b.plateau
    # as casedata.Run.widened: a lower bound no more once the scatter is at least the
    # blocks' SE, still one where the scatter was measured at another angle
    theta = float((meta.get("params") or {}).get("theta", "nan"))
    own = scatter.for_angle(theta)
    se = own.widen(mean, b.se, window[1] - window[0])
    foreign = own.theta is not None and not abs(own.theta - theta) < 1e-9
    return mean, se, foreign or (not b.plateau and not math.sqrt(max(se * se - b.se * b.se, 0.0)) >= b.se)


def compare(preset_dir, ref_dir, scatter):
    """The markdown cell: "A-B t0: +x.xx % (+z SE)" over the two windows' overlap, "at
    most z SE" where a blocking reached no plateau, or why there is none."""
    meta_p, meta_r = (load_json(os.path.join(d, "meta.json")) or {} for d in (preset_dir, ref_dir))
    wp, wr = sampled_window(preset_dir, meta_p), sampled_window(ref_dir, meta_r)
    if wp is None or wr is None:
        return "n/a (a window not known)"
    window = (max(wp[0], wr[0]), min(wp[1], wr[1]))
    if window[1] <= window[0]:
        return "no common window"
    p, r = over(preset_dir, window, scatter), over(ref_dir, window, scatter)
    if p is None or r is None:
        return f"{window[0]:.4g}-{window[1]:.4g} t0: fewer than {MIN_CYCLES} cycles or no bulk series"
    rel = p[0] / r[0] - 1 if r[0] else math.nan
    combined = math.hypot(p[1], r[1])
    z = (p[0] - r[0]) / combined if combined > 0 else math.nan
    count = f"at most {abs(z):.1f} SE" if p[2] or r[2] else f"{z:+.1f} SE"
    return f"{window[0]:.4g}-{window[1]:.4g} t0: {100 * rel:+.2f} % ({count})"
