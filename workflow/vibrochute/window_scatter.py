"""How far the mean of one sample window wanders between back-to-back windows of a steady
flow, and the standard errors widened by it.

A profile's standard error comes from blocks inside its one sample window. When the flow
remembers its state about as long as the window lasts (the paper scene's 24 degree flow
relaxes over 218 t0; its windows are 200 t0), the blocks cannot see the slow wandering:
their SEs were 7-14 times smaller than the scatter of back-to-back window means. That
scatter is measured once per scene on a long steady run (workflow/window_scatter.py
writes docs/measured/window-scatter-<scene>.json) and added in quadrature to the SE of
every window-mean velocity the preset table, the findings and the report compare:

    se_widened = sqrt(se_blocks^2 + (s u)^2),   s = relative scatter per window

(conservative: the blocks' part is counted twice, at most a factor sqrt(2)). A window
shorter than the measured one scatters more: s grows as sqrt(measured / window), an upper
bound (a window mean cannot scatter more than as if its blocks were independent); a
longer one keeps s (the part of the wandering slower than any window does not average
out). Applied to velocities (surface velocity, mean velocity, the u_x profile), whose
scale the wandering changes together; volume fraction and stresses keep their SEs.
"""
import json
import math
import os

from .files import load_json
from .layout import ROOT
from .thermo import stage_thermo

MIN_WINDOWS = 3  # a standard deviation from fewer window means is not a measurement


def scene_file(scene):
    return os.path.join(ROOT, "docs", "measured", f"window-scatter-{scene}.json")


def thermo_windows(source, every):
    """{window end time: (mean u_x, mean KE per particle)} over windows of `every` t0 of a
    flow stage directory's thermo, or the rows of a flow-history CSV
    (t,ux_mean,ke_pp: workflow/flow_history.py wrote it; a run whose logs are gone)."""
    if os.path.isdir(source):
        return windowed(stage_thermo(source), every)
    with open(source) as f:
        head = f.readline().strip()
        if head != "t,ux_mean,ke_pp":
            raise ValueError(f"{source}:1: expected the header t,ux_mean,ke_pp, found {head!r}")
        out = {}
        for lineno, line in enumerate(f, 2):
            try:
                t, vx, ke = (float(x) for x in line.split(","))
            except ValueError:
                raise ValueError(f"{source}:{lineno}: expected three numbers, found {line.strip()!r}")
            out[t] = (vx, ke)
    return out


def windowed(rows, every):
    """{window end time: (mean u_x, mean KE per particle)} of thermo rows (t, KE, u_x)."""
    out, window, t_next = {}, [], every
    for t, ke, vx in rows:
        window.append((ke, vx))
        if t >= t_next:
            n = len(window)
            out[t_next] = (sum(w[1] for w in window) / n, sum(w[0] for w in window) / n)
            window, t_next = [], t_next + every
    return out


def window_means(table, t_first, width):
    """Mean u_x of back-to-back windows of `width` t0 ending at t_first, t_first + width,
    ... up to the table's end: [(end time, mean)]."""
    out, t = [], t_first
    while t <= max(table) + 1e-9:
        sel = [vx for tt, (vx, _) in table.items() if t - width < tt <= t + 1e-9]
        if sel:
            out.append((t, sum(sel) / len(sel)))
        t += width
    return out


def scatter(means):
    """(mean, standard deviation) of window means, or None for fewer than MIN_WINDOWS."""
    values = [m for _, m in means]
    if len(values) < MIN_WINDOWS:
        return None
    mean = sum(values) / len(values)
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))


class WindowScatter:
    """A scene's measured relative scatter of window-mean velocities (`load` reads the
    JSON workflow/window_scatter.py wrote)."""

    def __init__(self, relative, width, path):
        self.relative, self.width, self.path = relative, width, path

    def relative_for(self, window):
        """The relative scatter of a window of `window` t0 (see the module docstring); a
        single frame (no window) has no bound."""
        if window <= 0:
            return math.inf
        return self.relative * math.sqrt(self.width / window) if window < self.width else self.relative

    def widen(self, value, se, window):
        rel = self.relative_for(window)
        return math.inf if math.isinf(rel) else math.hypot(se, rel * abs(value))

    def describe(self):
        return (f"{self.relative:.2%} of the velocity per {self.width:g} t0 window "
                f"({os.path.relpath(self.path, ROOT)})")


def load(path):
    """The WindowScatter of a JSON file; an error names the file and what was expected."""
    try:
        with open(path) as f:
            data = json.load(f)
        return WindowScatter(float(data["u_x"]["relative_scatter"]), float(data["window_t0"]), path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: {exc}")
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: expected u_x.relative_scatter and window_t0 (numbers), missing {exc}")


def widened_se(floor, value, se, stage_dir):
    """se of a window-mean velocity of the stage in stage_dir widened by the scatter, or se
    unchanged without a measurement (floor None)."""
    return se if floor is None else floor.widen(value, se, sample_window(stage_dir))


def sample_window(stage_dir):
    """The time a stage's profiles average over, t0: first to last frame of profiles.json
    (chutepost profiles) at the stage's dt (meta.json)."""
    prof = load_json(os.path.join(stage_dir, "profiles.json"))
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    try:
        return (float(prof["last_step"]) - float(prof["first_step"])) * float(meta["dt"])
    except (TypeError, KeyError, ValueError):
        raise ValueError(f"{stage_dir}: expected profiles.json with first_step and last_step "
                         "and meta.json with dt")


def choose(scene, choice=None):
    """The scatter a report uses: `choice` a JSON path, "none" (the blocks' SEs only), or
    None for the scene's own measurement when it has one."""
    if choice == "none":
        return None
    if choice:
        return load(choice)
    path = scene_file(scene)
    return load(path) if os.path.exists(path) else None


def note(floor):
    """One sentence for a report: how its velocity SEs were made."""
    if floor is None:
        return ("Standard errors from blocks inside each sample window only (no window-to-window "
                "scatter applied: they are too small where the flow wanders more slowly than a window).")
    return ("Standard errors of window-mean velocities (u_surface, u_mean, the vibration effect, "
            "the u_x profile) include the window-to-window scatter, " + floor.describe() +
            ", in quadrature; BVF and stresses from blocks inside each window only.")
