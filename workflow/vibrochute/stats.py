"""Statistics of time series on the Python side: the trend test and the blocking
analysis of a standard error. chutepost's are the reference (postproc/src/cg/steady.cpp,
profile_fields.cpp); these follow the same rules so that a number means the same in a
report written by either."""
import math
from dataclasses import dataclass

MIN_BLOCKS = 4  # fewest blocks an SE is taken from (chutepost's kMinBlocks)


@dataclass
class Blocking:
    se: float           # standard error of the mean
    block_len: int      # samples per block at which it was taken
    blocks: int         # blocks it was taken from
    plateau: bool       # False: no block length qualified, the series is too short


def blocking(xs):
    """Standard error of the mean of a correlated series by blocking (Flyvbjerg and
    Petersen 1989), as chutepost does it: blocks of L = 1, 2, 4, ... consecutive samples
    (the oldest N mod L left out) while at least MIN_BLOCKS remain; SE(L) is the scatter
    of the block means over sqrt(blocks), taken at the smallest L with
    L^3 > 2 N (SE(L) / SE(1))^4 (Lee et al., Phys. Rev. E 83, 066706 (2011)); when none
    qualifies, the largest L is reported with plateau False."""
    n = len(xs)
    if n < 2:
        return Blocking(float("nan"), 1, n, False)
    se1, best, length = None, None, 1
    while n // length >= MIN_BLOCKS:
        blocks = n // length
        skip = n - blocks * length
        means = [sum(xs[skip + j * length: skip + (j + 1) * length]) / length for j in range(blocks)]
        mean = sum(means) / blocks
        se = math.sqrt(sum((m - mean) ** 2 for m in means) / (blocks - 1) / blocks)
        if se1 is None:
            se1 = se
        ratio = se / se1 if se1 > 0 else 0.0  # SE(1) = 0: an exact series
        best = Blocking(se, length, blocks, False)
        if length ** 3 > 2 * n * ratio ** 4:
            best.plateau = True
            return best
        length *= 2
    return best if best else Blocking(se1 or float("nan"), 1, n, False)


@dataclass
class Trend:
    slope: float
    slope_se: float
    mean: float
    inflation: float = 1.0  # factor the independent-points SE was multiplied by
    plateau: bool = True    # False: the residuals' blocking found no plateau (too short)

    @property
    def significance(self):
        """slope / SE (0 for an exact flat series, inf for an exact sloped one)."""
        if self.slope_se > 0:
            return self.slope / self.slope_se
        return 0.0 if self.slope == 0 else math.inf


def trend(points, correlated=False):
    """Least-squares slope of (t, u) points and its standard error. With correlated, the
    points are a time series whose residuals remember: the SE of the slope is inflated
    by the blocking analysis of the residuals, SE_blocked / SE_independent (the square
    root of the effective number of samples per independent one)."""
    n = len(points)
    mt = sum(t for t, _ in points) / n
    mu = sum(u for _, u in points) / n
    stt = sum((t - mt) ** 2 for t, _ in points)
    slope = sum((t - mt) * (u - mu) for t, u in points) / stt
    residuals = [u - mu - slope * (t - mt) for t, u in points]
    rss = sum(r * r for r in residuals)
    se = (rss / (n - 2) / stt) ** 0.5
    inflation, plateau = 1.0, True
    if correlated and rss > 0:
        b = blocking(residuals)
        naive = math.sqrt(rss / n / (n - 1))
        inflation = max(1.0, b.se / naive) if naive > 0 and math.isfinite(b.se) else 1.0
        plateau = b.plateau
    return Trend(slope, se * inflation, mu, inflation, plateau)


def fit_approach(points):
    """u = u_inf - D exp(-t / tau): tau on a log grid, u_inf and D by least squares;
    returns (tau, u_inf, D)."""
    best = None
    for k in range(241):
        tau = 10.0 * 10 ** (k / 80)  # 10 .. 10^4 t0
        xs = [math.exp(-t / tau) for t, _ in points]
        n = len(points)
        mx, mu = sum(xs) / n, sum(u for _, u in points) / n
        sxx = sum((x - mx) ** 2 for x in xs)
        if sxx <= 0:
            continue
        c = sum((x - mx) * (u - mu) for x, (_, u) in zip(xs, points)) / sxx
        rss = sum((u - mu - c * (x - mx)) ** 2 for x, (_, u) in zip(xs, points))
        if best is None or rss < best[0]:
            best = (rss, tau, mu - c * mx, -c)
    return best[1], best[2], best[3]
