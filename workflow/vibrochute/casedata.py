"""The post-processed outputs of a stage folder as measured values with standard errors,
and the tests the findings are built from (vibrochute.findings): a Value, a Run (one
stage folder's bulk, profiles, balance, network and flow-curve outputs), a Report of
verdicts, and the comparisons (near, extreme_near, fundamental, both) that treat a miss by
less than 2 SE as undecided rather than as a verdict."""
import csv
import functools
import json
import math
import os
from statistics import NormalDist

from .window_scatter import widened


def read_rows(path):
    """Rows of a CSV as dicts of floats (non-numeric fields kept as text); None if absent."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = []
        for r in csv.DictReader(f):
            rows.append({k: _number(v) for k, v in r.items()})
        return rows


def read_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def _number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v


class Value:
    """A measured number with its standard error; lower_bound: the SE is a lower bound
    (its blocking analysis reached no plateau: the series is short for its memory),
    written ">=" (1.13 +/- >=0.0045)."""

    def __init__(self, v, se=0.0, lower_bound=False):
        self.v, self.se, self.lower_bound = v, se, lower_bound

    def __format__(self, spec):
        """f"{x:.3f}": the value in that format (.4g by default), the SE in .2g."""
        se = f"{self.se:.2g}" if math.isfinite(self.se) else "n/a (one block)"
        bound = ">=" if self.lower_bound and math.isfinite(self.se) else ""
        return f"{self.v:{spec or '.4g'}} +/- {bound}{se}"

    def __str__(self):
        return format(self)


# What findings.md and reproduction.md say of an SE written ">="
LOWER_BOUND_NOTE = ("An SE written >=x is a lower bound: its blocking analysis reached no "
                    "plateau (blocks not yet longer than the series' memory), so the true "
                    "error may be larger; a verdict resting on it is less firm than its SE says.")


def fitted(v, se, values):
    """A number fitted to `values` (a fundamental's amplitude or peak) as a Value: its SE
    a lower bound where any value's is."""
    return Value(v, se, any(x.lower_bound for x in values))


def lower_bound(row, name):
    """Whether chutepost's blocking analysis of `name` in a row of its outputs (bulk.csv,
    bulk-cycle.csv, profiles.csv, network.csv) found no plateau (its NAME_plateau 0; older
    outputs without the column: not known)."""
    return row.get(name + "_plateau") == 0


def value_of(row, name):
    """Column `name` of a chutepost output row as a Value: NAME, NAME_se, NAME_plateau."""
    return Value(row[name], row[name + "_se"], lower_bound(row, name))


def ratio(a, b):
    """a / b with first-order error propagation."""
    r = a.v / b.v
    return Value(r, abs(r) * math.hypot(a.se / a.v if a.v else 0.0, b.se / b.v),
                 a.lower_bound or b.lower_bound)


def mean_of(values):
    """Mean of independent Values."""
    n = len(values)
    return Value(sum(x.v for x in values) / n, math.sqrt(sum(x.se ** 2 for x in values)) / n,
                 any(x.lower_bound for x in values))


def mean_of_correlated(values):
    """Mean of Values whose errors move together, with the mean of their SEs: the error
    of a mean of positively correlated values is at most that, an upper bound. Depth bins
    are such values (the stress and packing of neighbouring bins rise and fall with the
    bed's load; the centred gradients of a depth mean of A telescope to the stresses at its
    ends), and so are the phase bins of a cycle (their blocks are the same cycles)."""
    n = len(values)
    return Value(sum(x.v for x in values) / n, sum(x.se for x in values) / n,
                 any(x.lower_bound for x in values))


WITHIN_SE = "within 2 SE"
# The verdict of a finding the data neither show nor exclude (missed by less than 2 SE, or
# turned by phi_c's uncertainty: the criterion beside it says which). Its own verdict;
# never counted as holding.
UNDECIDED = "undecided"


def fundamental(values, phases, harmonic=1):
    """First harmonic (or the given one, k) of a periodic phase series, v(p) ~ c + R
    cos(2 pi k (p - peak)), by least squares over equally spaced phases (errors of the
    phases independent): (R, R_se, peak, peak_se), peak in cycles (of the first harmonic:
    one of the k peaks)."""
    n = len(values)
    cos = [math.cos(2 * math.pi * harmonic * p) for p in phases]
    sin = [math.sin(2 * math.pi * harmonic * p) for p in phases]
    a = 2 / n * sum(v.v * c for v, c in zip(values, cos))
    b = 2 / n * sum(v.v * s for v, s in zip(values, sin))
    a_se = 2 / n * math.sqrt(sum((v.se * c) ** 2 for v, c in zip(values, cos)))
    b_se = 2 / n * math.sqrt(sum((v.se * s) ** 2 for v, s in zip(values, sin)))
    r2 = a * a + b * b
    R = math.sqrt(r2)
    if r2 == 0:
        return 0.0, math.hypot(a_se, b_se), float("nan"), float("inf")
    R_se = math.sqrt((a * a_se) ** 2 + (b * b_se) ** 2) / R
    peak = (math.atan2(b, a) / (2 * math.pi * harmonic)) % 1.0
    peak_se = math.sqrt((a * b_se) ** 2 + (b * a_se) ** 2) / r2 / (2 * math.pi * harmonic)
    return R, R_se, peak, peak_se


# A fundamental and where it peaks need this many phase bins at least
MIN_PHASES = 4


def phase_resolved(values):
    """A phase series a harmonic fit can judge: MIN_PHASES bins or more, every SE a
    number (a phase bin of a single block has none)."""
    return len(values) >= MIN_PHASES and all(math.isfinite(v.v) and math.isfinite(v.se) for v in values)


def unresolved_text(values):
    """Why a phase series cannot be fitted: its bins and whether their SEs are known."""
    known = "known" if all(math.isfinite(v.se) for v in values) else "unknown"
    finite = "" if all(math.isfinite(v.v) for v in values) else ", a value not a number"
    return f"{len(values)} phase bins, SEs {known}{finite} (a fit needs {MIN_PHASES} with SEs)"


def peak_of(values, phases):
    """Where a phase series (equally spaced phases, periodic) is highest: the highest bin's
    phase moved to the vertex of the parabola through it and its two neighbours, with the
    SE of that phase from the three bins' errors; (peak, peak_se) in cycles. Not the
    fundamental's phase: a wave that is not a sine peaks elsewhere (the 24 degree f = 0.1
    BVF is highest at 0.75, its fundamental at 0.885)."""
    n = len(values)
    k = max(range(n), key=lambda i: values[i].v)
    lo, mid, hi = values[(k - 1) % n], values[k], values[(k + 1) % n]
    curvature = lo.v - 2 * mid.v + hi.v  # <= 0 at the highest bin
    if curvature == 0:  # flat top: the bin itself
        return phases[k] % 1.0, 0.5 / n
    shift = 0.5 * (lo.v - hi.v) / curvature  # in bins, within +/- 1/2
    # d shift / d (lo, mid, hi)
    grads = ((hi.v - mid.v) / curvature ** 2, (lo.v - hi.v) / curvature ** 2, (mid.v - lo.v) / curvature ** 2)
    shift_se = math.sqrt(sum((g * x.se) ** 2 for g, x in zip(grads, (lo, mid, hi))))
    return (phases[k] + shift / n) % 1.0, shift_se / n


def extreme_near(values, phases, target, tol, lowest=False):
    """Verdict and text: the series' highest (lowest) phase, peak_of, lies within tol
    (cycles) of target. A series without a significant oscillation (fundamental amplitude
    R < 3 SE) has no peak to speak of: False; one too short or without SEs cannot tell:
    None (not measured); a peak off by less than tol + 2 SE: undecided."""
    if not phase_resolved(values):
        return None, unresolved_text(values)
    R, R_se, phase, _ = fundamental(values, phases)
    signed = [Value(-v.v, v.se, v.lower_bound) for v in values] if lowest else values
    peak, peak_se = peak_of(signed, phases)
    text = (f"{'lowest' if lowest else 'highest'} at phase {fitted(peak, peak_se, values):.3g} "
            f"(fundamental: amplitude {fitted(R, R_se, values):.3g}, peak {phase:.3g})")
    if not R > 3 * R_se:
        return False, text + "; amplitude not significant"
    off = phase_distance(peak, target)
    if off <= tol:
        return True, text
    if off <= tol + 2 * peak_se:
        return WITHIN_SE, text
    # the vertex's SE takes the highest bin as known; a bin near the target within 2 SE of
    # it (a flat top, a second peak as high) leaves where the series peaks undecided
    top = max(signed, key=lambda v: v.v)
    rivals = [v for p, v in zip(phases, signed) if phase_distance(p, target) <= tol + 1e-9]
    if any(top.v - v.v <= 2 * math.hypot(top.se, v.se) for v in rivals):
        return WITHIN_SE, text + "; a bin near the target as high within 2 SE"
    return False, text


@functools.lru_cache(maxsize=None)
def selection_bias(n):
    """E[max of n independent standard normals] (0 for one, 1/sqrt(pi) for two, 1.42 for
    eight): how many of its SEs the highest of n estimates sits, on average, above its true
    value when all n are alike. Where they are unlike (one phase far above the rest), or
    correlated as neighbouring phases are, the bias is smaller: taking this one off is the
    cautious side of a claim "at some phase"."""
    if n <= 1:
        return 0.0
    unit, h = NormalDist(), 1e-3
    return h * sum(x * n * unit.pdf(x) * unit.cdf(x) ** (n - 1) for x in (-9 + h * i for i in range(18001)))


def amplitude_threshold(z_one, looks):
    """The threshold, in SEs, at which any of `looks` independent Fourier amplitudes is
    significant as often by chance as one amplitude is at z_one (Sidak): without a signal
    an amplitude over the SE of its components is Rayleigh, above z with probability
    exp(-z^2 / 2) (1.1 % at 3 SE). 3 SE at one look, 3.22 at two, 3.84 at eighteen: for
    "some harmonic is significant" over several harmonics."""
    one = math.exp(-z_one ** 2 / 2)
    each = 1.0 - (1.0 - one) ** (1.0 / max(1, looks))
    return math.sqrt(-2.0 * math.log(each))


def highest_of(values, own_se=None):
    """(index of the highest Value, that Value less the bias of picking it among
    len(values)): what a claim "at some phase" is judged on, so that the scatter of n
    phases alone does not make it true (the multiple looks of taking a maximum). The bias
    is in units of each value's own SE (own_se, default its SE): the part of its error
    the other phases do not share. An error all phases share (the window's wander, the NV
    value a ratio divides by) moves them together and does not pick the highest."""
    k = max(range(len(values)), key=lambda i: values[i].v)
    top, se = values[k], (own_se[k] if own_se else values[k].se)
    return k, Value(top.v - selection_bias(len(values)) * se, top.se, top.lower_bound)


def at_some_phase(values, test, own_se=None):
    """(index of the highest Value, it less the bias of picking it, the verdict) of a claim
    "at some phase" that a one-sided test (a Value -> True, WITHIN_SE or False, passing
    above a bound) makes of the highest: true only when the highest less its bias passes
    (highest_of), so that the scatter of the phases alone does not make it true more often
    than one look would; excluded only when the highest as measured fails (then every
    phase, lower still, fails too); undecided between. own_se: as highest_of."""
    k, corrected = highest_of(values, own_se)
    verdict = test(corrected)
    if verdict is not True:
        raw = test(values[k])
        verdict = WITHIN_SE if (raw is True or WITHIN_SE in (raw, verdict)) else False
    return k, corrected, verdict


def highest_in_band(values, target, tol, own_se=None):
    """(index of the highest Value, it less the bias of picking it, the verdict) of "the
    highest phase is within tol of target" (near's rule, cautious at both edges): the
    measured highest and the one less its bias (highest_of) bracket the true highest, so
    within only when the corrected one is above the band's lower edge and the measured one
    below its upper edge; excluded only when the measured one is below the band by 2 SE or
    the corrected one above it by 2 SE; undecided between."""
    k, corrected = highest_of(values, own_se)
    top, se = values[k], values[k].se
    low, high = target - tol, target + tol
    if corrected.v > low and top.v < high:
        return k, corrected, True
    if not math.isfinite(se) or top.v <= low - 2 * se or corrected.v >= high + 2 * se:
        return k, corrected, False
    return k, corrected, WITHIN_SE


def near(value, target, tol):
    """True when |value - target| < tol; WITHIN_SE when only the band widened by 2 standard
    errors reaches the value (the data do not exclude the finding); else False."""
    off = abs(value.v - target)
    if off < tol:
        return True
    return WITHIN_SE if math.isfinite(value.se) and off < tol + 2 * value.se else False


def exceeds(gaps):
    """Verdict of "every d above 0" for (d, se) pairs, the project's convention: each d
    more than 2 SE above 0, True; all above 0 but not all by 2 SE, WITHIN_SE (undecided);
    else False. An SE that is not a finite number leaves it None (not measured)."""
    if not all(math.isfinite(se) for _, se in gaps):
        return None
    if all(d > 2 * se for d, se in gaps):
        return True
    return WITHIN_SE if all(d > 0 for d, _ in gaps) else False


def in_se(d, se, lower_bound=False):
    """d in units of se for a report ("n/a" where se is 0 or not a number); "at most z"
    where se is a lower bound (the count of SEs is then an upper bound)."""
    if not (math.isfinite(se) and se > 0):
        return "n/a"
    if not lower_bound:
        return f"{d / se:.3g}"
    return f"at most {d / se:.3g}" if d >= 0 else f"{d / se:.3g} (in size at most)"


def both(*oks):
    """Verdict of a finding made of several tests: the weakest of them."""
    if False in oks:
        return False
    return WITHIN_SE if WITHIN_SE in oks else True


def phase_distance(a, b):
    """Distance between two phases on the unit circle of the cycle (0..0.5)."""
    d = abs(a - b) % 1.0
    return min(d, 1.0 - d)


# bulk.csv columns that are velocities: their window means wander with the whole bed
WINDOW_VELOCITIES = ("u_surface", "u_mean")
# A bed is static below this surface velocity, (g d)^1/2 (the 19 degree NV finding)
STATIC_SPEED = 0.05


def widened_value(scatter, theta, value, stage_dir, window=None):
    """`value` (a window-mean velocity of the stage at angle theta) widened by `scatter`
    (the one for that angle, or None): Run.widened says the rule."""
    v, se = widened(scatter, (value.v, value.se), stage_dir, window)
    part = math.sqrt(max(se * se - value.se * value.se, 0.0)) if math.isfinite(se) else 0.0
    foreign = (scatter is not None and None not in (scatter.theta, theta)
               and abs(scatter.theta - theta) > 1e-9)
    return Value(v, se, foreign or (value.lower_bound and not part >= value.se))


class Run:
    """The post-processed outputs of one stage directory (NV flow or vibrated); `scatter`,
    a scene's window-to-window scatter (vibrochute.window_scatter), widens the SEs of its
    cycle-mean velocities."""

    def __init__(self, path, scatter=None):
        self.path = path
        self.bulk = read_rows(os.path.join(path, "bulk.csv"))
        # the cycle means, their errors from the profiles' blocks (chutepost profiles
        # since bulk-cycle.csv exists; older outputs lack it)
        # (cycles = 0: written by chutepost balance --bulk from a profiles CSV alone, its
        # errors not from blocks, not taken)
        cycle = read_rows(os.path.join(path, "bulk-cycle.csv"))
        self.cycle = cycle[0] if cycle and cycle[0].get("cycles", 0) > 0 else None
        self.profiles = read_rows(os.path.join(path, "profiles.csv"))
        self.balance = read_rows(os.path.join(path, "balance.csv"))
        self.network = read_rows(os.path.join(path, "network.csv"))
        self.flowcurve = read_json(os.path.join(path, "flowcurve.json"))
        self.flow_check = read_json(os.path.join(path, "flow-check.json"))  # NV only
        meta = read_json(os.path.join(path, "meta.json")) or {}
        theta = (meta.get("params") or {}).get("theta")
        self.theta = float(theta) if theta is not None else None
        # a scene's measurements at several angles: this stage's own angle's
        self.scatter = scatter.for_angle(self.theta) if scatter is not None else None

    @property
    def present(self):
        """All a finding reads besides the optional network statistics."""
        return None not in (self.bulk, self.profiles, self.balance)

    def series(self, name):
        """Per-phase Values of a bulk.csv column."""
        return [value_of(r, name) for r in self.bulk]

    def widened(self, value, window=None):
        """A window-mean velocity's Value with its SE widened by the window-to-window
        scatter, the variation of a window's mean that no block within it sees (for a mean
        over `window` t0, default the stage's sample window): a lower bound no more once
        that scatter is at least the blocks' SE (a static bed's, near 0, leaves it one);
        unchanged without a scatter. A scatter measured at another angle leaves a lower
        bound: the 19 degree bed flows in bursts that the 24 degree flow's scatter does
        not know."""
        return widened_value(self.scatter, self.theta, value, self.path, window)

    def phases(self):
        return [r["phase"] for r in self.bulk]

    def cycle_mean(self, name):
        """Mean over the phase bins: bulk-cycle.csv's, whose error comes from blocks of
        whole cycles (the phases' correlation in it as it is), where the outputs have it;
        else from the phases' errors, a velocity's taken as independent and every other
        quantity's (BVF, BNS) as moving together (mean_of_correlated, an upper bound). A
        velocity's error is widened by the window-to-window scatter, which no block within
        one window sees."""
        if self.cycle is not None and name in self.cycle:
            value = value_of(self.cycle, name)
        elif name in WINDOW_VELOCITIES:
            value = mean_of(self.series(name))
        else:
            return mean_of_correlated(self.series(name))
        return self.widened(value) if name in WINDOW_VELOCITIES else value

    def bulk_stress_ratio(self, phase_bin):
        """tau / sigma_zz, the mean over the bulk bins of a phase: bulk.csv's, its error
        from the blocks, where the outputs have it; else the depth mean of the profiles,
        the bins' errors taken as moving together."""
        if self.bulk and "mu_zz" in self.bulk[phase_bin]:
            r = self.bulk[phase_bin]
            return value_of(r, "mu_zz") if math.isfinite(r["mu_zz"]) else None
        return self.depth_mean(self.profiles, "mu_zz", phase_bin)

    def bulk_bins(self, phase_bin, derivative=False):
        """Depth bins from the first above the base to the highest bulk bin, the profile
        bin whose top is bulk.csv's surface (whatever the bins' thickness and floor); for a
        quantity from a centred depth derivative, only bins whose neighbours are bulk bins
        too (the derivative of bin 1 reaches into the base bin 0, that of the highest bulk
        bin into the surface bin above it): chutepost's bins of mu_zz and of A/B."""
        surface = self.bulk[phase_bin]["surface"]
        rows = [r for r in self.profiles if int(r["phase_bin"]) == phase_bin]
        last = next((k for k, r in enumerate(rows)
                     if abs(r["z_hi"] - surface) <= 1e-6 * (r["z_hi"] - r["z_lo"])), None)
        if last is None:
            raise ValueError(f"{self.path}: bulk.csv's surface of phase bin {phase_bin}, {surface:g}, is the "
                             "top (z_hi) of no bin of profiles.csv: were they written by different runs "
                             "or binnings? (run chutepost profiles again)")
        return range(2, last) if derivative else range(1, last + 1)

    def bulk_rows(self, table, phase_bin, names, derivative=False):
        """The rows of a per-(phase, depth) table in the bulk bins of a phase (bulk_bins)
        whose columns `names` are all finite."""
        rows = [r for r in table if int(r["phase_bin"]) == phase_bin]
        return [rows[k] for k in self.bulk_bins(phase_bin, derivative)
                if k < len(rows) and all(math.isfinite(rows[k][n]) for n in names)]

    def depth_mean(self, table, name, phase_bin, derivative=False):
        sel = [value_of(r, name) for r in self.bulk_rows(table, phase_bin, (name,), derivative)]
        return mean_of_correlated(sel) if sel else None


class Report:
    def __init__(self):
        self.rows = []
        self.without_blocks = []  # stages read whose bulk series' errors are not the blocks'

    def add(self, angle, finding, measured, criterion, ok):
        """ok: True, False, None (not measured) or WITHIN_SE. An undecided row whose
        criterion does not say when it is undecided says it here: the band's 2 SE."""
        if ok == WITHIN_SE and "undecided" not in criterion:
            criterion += " (missed by less than 2 SE: undecided)"
        verdict = {None: "not measured", True: "consistent", False: "not consistent",
                   WITHIN_SE: UNDECIDED}[ok]
        self.rows.append((angle, finding, measured, criterion, verdict))

    def missing(self, angle, finding, what):
        self.add(angle, finding, f"missing: {what}", "", None)


VERDICTS = ("consistent", UNDECIDED, "not consistent", "not measured")


def cell(text):
    """A markdown table cell: a '|' inside would end it."""
    return str(text).replace("|", "\\|")
