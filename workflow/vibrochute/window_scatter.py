"""How far the mean of one sample window wanders between back-to-back windows of a steady
flow, and the standard errors widened by it.

A profile's standard error comes from blocks inside its one sample window. When the flow
remembers its state about as long as the window lasts (the paper scene's 24 degree flow
relaxes over 218 t0; its windows are 200 t0), the blocks cannot see the slow wandering
of the whole bed's velocity: the scatter of back-to-back window means is several times
their SEs (docs/pipeline.md, "Window-to-window scatter"). That scatter is measured per
scene and angle on long steady runs, pooled over several where one is not long enough
(workflow/window_scatter.py writes docs/measured/window-scatter-<scene>[-<theta>].json),
and added in quadrature to the SE of every window-mean velocity the preset table, the
findings and the report compare:

    se_widened = sqrt(se_blocks^2 + (s u)^2),   s = relative scatter per window

(conservative: the blocks' part is counted twice, at most a factor sqrt(2)). Windows of
another length: a shorter one scatters more, s sqrt(measured / window), an upper bound
as long as the velocity's autocorrelation is not negative (a window mean then scatters at
most as if its blocks were independent); a longer one keeps s, also an upper bound (the
wandering partly averages out over it, by an amount not measured). Applied to velocities
(surface velocity, mean velocity, the u_x profile), whose scale the wandering changes
together: the relative scatter is that of the bed's mean velocity, taken to hold for the
surface velocity and every bin too; each angle's measurement is applied to every case at
that angle, vibrated ones included (an angle without one takes the scene's main
measurement, its SEs then written as lower bounds: ScatterSet).
Volume fraction and stresses keep their SEs (assumed not to wander: the warm-started and
the from-rest 24 degree NV flows agree in BVF within 0.5 SE).
"""
import glob
import json
import math
import os

from .files import load_json
from .layout import ROOT
from .stage_report import sampled_window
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


def pooled_relative(groups):
    """(relative scatter, degrees of freedom) pooled over several runs' window means
    [(mean, sd, n)]: sqrt(sum (n - 1) (sd / mean)^2 / sum (n - 1)), the variance estimate
    of runs that share one relative scatter about their own means (each run's mean is
    its own: cases at different f flow at different speeds)."""
    dof = sum(n - 1 for _, _, n in groups)
    return math.sqrt(sum((n - 1) * (sd / mean) ** 2 for mean, sd, n in groups) / dof), dof


def mean_and_sd(means, least=MIN_WINDOWS):
    """(mean, standard deviation) of window means, or None for fewer than `least`."""
    values = [m for _, m in means]
    if len(values) < least:
        return None
    mean = sum(values) / len(values)
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))


class WindowScatter:
    """A scene's measured relative scatter of window-mean velocities (`load` reads the
    JSON workflow/window_scatter.py wrote)."""

    def __init__(self, relative, width, path, theta=None):
        self.relative, self.width, self.path, self.theta = relative, width, path, theta

    def relative_for(self, window):
        """The relative scatter of a window of `window` t0 (see the module docstring)."""
        if not window > 0:
            raise ValueError(f"a sample window of {window:g} t0 (a single frame) has no window-to-window "
                             "scatter to widen its SE with")
        return self.relative * math.sqrt(self.width / window) if window < self.width else self.relative

    def widen(self, value, se, window):
        return math.hypot(se, self.relative_for(window) * abs(value))

    def describe(self, alone=True):
        # measured at one angle; alone, applied to every case of the scene, at other angles
        # an assumption (a creeping bed's own block SEs are far larger anyway)
        where = f", measured at {self.theta:g} degrees" if self.theta else ""
        if alone and self.theta:
            where += "; applied to every angle: at other angles the SE so widened is written as a lower bound"
        return (f"{self.relative:.2%} of the velocity per {self.width:g} t0 window "
                f"({os.path.relpath(self.path, ROOT)}{where})")

    def for_angle(self, theta):
        return self


class ScatterSet:
    """A scene's measurements at several angles (one JSON each): a case takes the one of
    its own angle, else the first given (the scene's main measurement), whose SEs it
    then writes as lower bounds (casedata.Run)."""

    def __init__(self, scatters):
        self.scatters = scatters

    def for_angle(self, theta):
        for s in self.scatters:
            if None not in (s.theta, theta) and abs(s.theta - theta) < 1e-9:
                return s
        return self.scatters[0]

    def describe(self):
        return ("; ".join(s.describe(alone=False) for s in self.scatters)
                + "; each applied at its own angle, at any other the first, the SE so widened then written as "
                "a lower bound")


def load(path):
    """The WindowScatter of a JSON file; an error names the file and what was expected."""
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: expected a window-scatter JSON (workflow/window_scatter.py), {exc}")
    numbers = {}
    for key, get in (("u_x.relative_scatter", lambda d: d["u_x"]["relative_scatter"]),
                     ("window_t0", lambda d: d["window_t0"])):
        try:
            numbers[key] = float(get(data))
        except (KeyError, TypeError, ValueError):
            raise ValueError(f"{path}: expected {key}, a number, found none")
        if not (math.isfinite(numbers[key]) and numbers[key] > 0):
            raise ValueError(f"{path}: expected {key} > 0, found {numbers[key]:g}")
    theta = data.get("theta")
    return WindowScatter(numbers["u_x.relative_scatter"], numbers["window_t0"], path,
                         float(theta) if isinstance(theta, (int, float)) else None)


def sample_window(stage_dir):
    """The time a stage's profiles average over, t0: first to last frame of profiles.json
    (chutepost profiles) at the stage's dt (meta.json)."""
    window = sampled_window(stage_dir, load_json(os.path.join(stage_dir, "meta.json")) or {})
    if window is None:
        raise ValueError(f"{stage_dir}: expected profiles.json with first_step and last_step and meta.json "
                         "with dt, numbers")
    return window[1] - window[0]


def widened(scatter, value, stage_dir, window=None):
    """A window-mean velocity of the stage in stage_dir, (value, se), with its SE widened
    by the scene's scatter for a mean over `window` t0 (default: the stage's sample
    window); unchanged without a measurement (scatter None)."""
    v, se = value
    if scatter is None:
        return v, se
    try:
        return v, scatter.widen(v, se, window if window is not None else sample_window(stage_dir))
    except ValueError as exc:
        raise ValueError(exc if str(exc).startswith(stage_dir) else f"{stage_dir}: {exc}")


def choose(scene, choice=None):
    """The scatter a report uses: `choice` a JSON path or several separated by commas (one
    per angle, the first the scene's main measurement: a ScatterSet), "none" (the blocks'
    SEs only), or None for the scene's own measurement when it has one (none without a
    scene)."""
    if choice == "none" or (choice is None and scene is None):
        return None
    if choice:
        paths = [path for path in choice.split(",") if path]
    else:  # the main measurement, then those at other angles (SCENE-THETA), as make's WINDOW_SCATTER
        main = scene_file(scene)
        paths = [main] + sorted(glob.glob(os.path.splitext(main)[0] + "-*.json")) if os.path.exists(main) else []
    scatters = [load(path) for path in paths]
    if not scatters:
        return None
    return scatters[0] if len(scatters) == 1 else ScatterSet(scatters)


def note(scatter):
    """One sentence for a report: how its velocity SEs were made."""
    if scatter is None:
        return ("Standard errors from blocks inside each sample window only (no window-to-window "
                "scatter applied: they are too small where the flow wanders more slowly than a window).")
    return ("Standard errors of window-mean velocities (u_surface, u_mean, the vibration effect, "
            "the u_x profile) include the window-to-window scatter, " + scatter.describe() +
            ", in quadrature; BVF and stresses from blocks inside each window only.")
