"""vibrochute.stats on synthetic series with known answers: the blocking SE of an AR(1)
series against its exact value, a series too short for its memory flagged, and the
trend test's false alarms on correlated noise without a trend (independent points: far
too many; correlated=True: near the nominal rate)."""
import math
import random
import unittest

from vibrochute.stats import blocking, trend


def ar1(n, rho, rng, sigma=1.0):
    """x_k = rho x_{k-1} + e_k, started in its stationary state."""
    x = rng.gauss(0, sigma / math.sqrt(1 - rho * rho))
    out = []
    for _ in range(n):
        x = rho * x + rng.gauss(0, sigma)
        out.append(x)
    return out


def true_se(n, rho, sigma=1.0):
    """Exact SE of the mean of n AR(1) samples (stationary variance s2, lag-k rho^k)."""
    s2 = sigma * sigma / (1 - rho * rho)
    var = n + 2 * sum((n - k) * rho ** k for k in range(1, n))
    return math.sqrt(s2 * var) / n


class Blocking(unittest.TestCase):
    def test_se_of_ar1_within_20_percent(self):
        rng = random.Random(15485863)
        for rho in (0.0, 0.9, 0.98):
            n = 20000
            ses = [blocking(ar1(n, rho, rng)).se for _ in range(40)]
            rms = math.sqrt(sum(s * s for s in ses) / len(ses))
            self.assertAlmostEqual(rms / true_se(n, rho), 1.0, delta=0.2, msg=f"rho={rho}")

    def test_short_series_is_flagged(self):
        rng = random.Random(67867967)
        b = blocking(ar1(200, 0.995, rng))  # correlation time about 200 samples
        self.assertFalse(b.plateau)
        b = blocking(ar1(20000, 0.5, rng))
        self.assertTrue(b.plateau)
        self.assertGreater(b.block_len, 1)

    def test_independent_samples_take_no_blocks(self):
        rng = random.Random(104395301)
        xs = [rng.gauss(0, 1) for _ in range(4096)]
        b = blocking(xs)
        self.assertAlmostEqual(b.se, 1 / 64, delta=0.2 / 64)


class Trend(unittest.TestCase):
    def false_alarms(self, correlated, rho=0.95, n=2000, runs=200):
        rng = random.Random(15485863)
        hits = 0
        for _ in range(runs):
            pts = list(enumerate(ar1(n, rho, rng)))
            if abs(trend(pts, correlated=correlated).significance) > 2:
                hits += 1
        return hits / runs

    def test_correlated_noise_fools_the_independent_test(self):
        self.assertGreater(self.false_alarms(correlated=False), 0.4)

    def test_correlated_trend_keeps_false_alarms_near_nominal(self):
        # nominal 4.6 % for |t| > 2 with a known SE; the blocked SE comes from a few
        # blocks (7 to 15 here), so |t| has Student-t tails: measured 9 % (independent
        # points: 73 %)
        self.assertLess(self.false_alarms(correlated=True), 0.15)

    def test_a_real_trend_is_found_through_correlated_noise(self):
        rng = random.Random(67867967)
        noise = ar1(400, 0.95, rng)
        pts = [(k, 0.02 * k + e) for k, e in enumerate(noise)]  # 8 units over the series
        fit = trend(pts, correlated=True)
        self.assertAlmostEqual(fit.slope, 0.02, delta=0.005)
        self.assertGreater(fit.significance, 2)
        self.assertGreater(fit.inflation, 2)


if __name__ == "__main__":
    unittest.main()
