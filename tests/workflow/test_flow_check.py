"""The steady-flow criterion of workflow/flow_check.py on fabricated thermo histories
with known answers: noise about a constant passes, a drift of a few percent fails, a
significant but tiny drift passes through the tolerance, too short a window is refused."""
import math
import random
import unittest

from vibrochute import flow_criterion as FC

T_FROM, T_TO, EVERY = 1800.0, 2000.0, 10.0


def history(u_of_t, noise, seed=7):
    """(time, ke, vx) thermo rows every 0.1 t0 over 0-2000 t0; KE = u^2 / 2 + noise."""
    rng = random.Random(seed)
    rows = []
    for k in range(20001):
        t = 0.1 * k
        u = u_of_t(t) + rng.gauss(0, noise)
        rows.append((t, 0.5 * u * u, u))
    return rows


def wandering(u_of_t, sigma, memory, seed=7):
    """Thermo rows whose u_x wanders: AR(1) noise of standard deviation sigma with a
    correlation time of `memory` t0 (the paper flow wanders by 0.5-1 % over ~100 t0)."""
    rng = random.Random(seed)
    rho = math.exp(-0.1 / memory)
    e = rng.gauss(0, sigma)
    rows = []
    for k in range(20001):
        t = 0.1 * k
        e = rho * e + rng.gauss(0, sigma * math.sqrt(1 - rho * rho))
        u = u_of_t(t) + e
        rows.append((t, 0.5 * u * u, u))
    return rows


def criterion(rows, **kw):
    args = dict(u_tol=0.005, ke_tol=0.01)
    args.update(kw)
    return FC.thermo_criterion(rows, T_FROM, T_TO, EVERY, **args)


class WindowMeans(unittest.TestCase):
    def test_whole_windows_aligned_to_the_sample_window(self):
        rows = [(t / 10, 0.0, t / 10) for t in range(0, 20001)]
        means = FC.window_means(rows, T_FROM, T_TO, EVERY)
        self.assertEqual(sorted(means), [T_FROM + EVERY * (k + 1) for k in range(20)])
        # (1800, 1810]: 1800.1 .. 1810.0, mean 1805.05
        self.assertAlmostEqual(means[1810.0][0], 1805.05, places=9)


class Criterion(unittest.TestCase):
    def test_noise_about_a_constant_is_steady(self):
        verdicts, error = criterion(history(lambda t: 11.5, noise=0.3))
        self.assertIsNone(error)
        self.assertTrue(verdicts["u_x"]["steady"], verdicts["u_x"])
        self.assertTrue(verdicts["ke"]["steady"], verdicts["ke"])

    def test_a_drift_of_two_percent_is_not(self):
        # +2 % of u over the 200 t0 window, well resolved by the noise
        verdicts, _ = criterion(history(lambda t: 11.5 * (1 + 1e-4 * (t - T_FROM)), noise=0.05))
        self.assertFalse(verdicts["u_x"]["steady"])
        self.assertAlmostEqual(verdicts["u_x"]["relative_drift"], 0.02, delta=0.002)
        self.assertFalse(verdicts["ke"]["steady"])
        self.assertGreater(verdicts["u_x"]["slope_over_se"], 2)

    def test_a_tiny_significant_drift_passes_through_the_tolerance(self):
        # +0.2 % over the window, 20+ standard errors: significant, below u_tol 0.5 %
        rows = history(lambda t: 11.5 * (1 + 1e-5 * (t - T_FROM)), noise=0.001)
        verdicts, _ = criterion(rows)
        self.assertGreater(verdicts["u_x"]["slope_over_se"], 20)
        self.assertTrue(verdicts["u_x"]["steady"])
        # and without the tolerance it fails
        strict, _ = criterion(rows, u_tol=0.0, ke_tol=0.0)
        self.assertFalse(strict["u_x"]["steady"])

    def test_wandering_without_a_trend_is_steady(self):
        # memory 2 t0 (20 thermo rows): rows taken as independent make this wander a
        # trend (|slope / SE| ~ 6); blocked, the SE grows by the exact AR(1) factor
        # sqrt((1 + rho) / (1 - rho)) = 6.3 (measured rms 6.2 over 40 seeds) and most
        # seeds pass (measured 35 of 40; Student-t tails of an SE from few blocks)
        verdicts = [criterion(wandering(lambda t: 11.5, 0.05, 2.0, seed), u_tol=0.0, ke_tol=0.0)[0]["u_x"]
                    for seed in range(20)]
        rho = math.exp(-0.1 / 2.0)
        rms = math.sqrt(sum(v["se_inflation"] ** 2 for v in verdicts) / len(verdicts))
        self.assertAlmostEqual(rms / math.sqrt((1 + rho) / (1 - rho)), 1.0, delta=0.15)
        # (tolerance 0: no window resolves it, so none is called steady; the trend test alone)
        self.assertGreaterEqual(sum(abs(v["slope_over_se"]) <= 2.0 for v in verdicts), 15)
        self.assertFalse(any(v["steady"] for v in verdicts))
        self.assertGreaterEqual(sum(v["se_plateau"] for v in verdicts), 14)

    def test_a_window_shorter_than_the_memory_is_flagged(self):
        # memory 20 t0: 10 correlation times in the window, too few for a plateau
        # (measured: plateau in 2 of 40 seeds)
        verdicts = [criterion(wandering(lambda t: 11.5, 0.05, 20.0, seed), u_tol=0.0, ke_tol=0.0)[0]["u_x"]
                    for seed in range(20)]
        self.assertLessEqual(sum(v["se_plateau"] for v in verdicts), 5)

    def test_a_drift_through_wandering_noise_is_not_steady(self):
        # +2 % over the window through the same wander: found
        verdicts, _ = criterion(wandering(lambda t: 11.5 * (1 + 1e-4 * (t - T_FROM)), 0.05, 20.0),
                                u_tol=0.005)
        self.assertFalse(verdicts["u_x"]["steady"])
        self.assertGreater(verdicts["u_x"]["slope_over_se"], 2)

    def test_a_noisy_creep_is_not_steady(self):
        # a creep like the reference 19 degree bed's at 100-300 t0: u_x about 0.08 drifting
        # by 25 % over the window under a wander of 60 % of its size (memory 20 t0); this
        # seed's fitted drift is 13 +/- 51 %: within 2 SE and of no significance, but the
        # window resolves nothing near the tolerance: not steady
        verdicts, _ = criterion(wandering(lambda t: 0.08 * (1 + 1.25e-3 * (t - 1900.0)), 0.05, 20.0, seed=3))
        v = verdicts["u_x"]
        self.assertLessEqual(abs(v["slope_over_se"]), 2.0, v)
        self.assertGreater(v["relative_drift_se"], 0.4, v)
        self.assertFalse(v["resolves_tolerance"])
        self.assertFalse(v["steady"], v)

    def test_a_drift_beyond_the_tolerance_is_not_steady_however_insignificant(self):
        # a 24 degree flow (11.5) drifting by 0.66 % through a wander of memory 2 t0: within
        # 1.7 SE (drift SE 0.40 %) but beyond the 0.5 % tolerance: not steady, however
        # insignificant; the same wander without the
        # drift, resolved and within the tolerance: steady
        verdicts, _ = criterion(wandering(lambda t: 11.5 * (1 + 3e-5 * (t - 1900.0)), 0.08, 2.0, seed=0))
        v = verdicts["u_x"]
        self.assertGreater(v["relative_drift"], 0.005, v)
        self.assertLessEqual(abs(v["slope_over_se"]), 2.0, v)
        self.assertFalse(v["steady"], v)
        verdicts, _ = criterion(wandering(lambda t: 11.5, 0.05, 2.0, seed=5))
        v = verdicts["u_x"]
        self.assertTrue(v["resolves_tolerance"] and v["steady"], v)

    def test_a_bed_at_rest_is_static(self):
        # creep of 1e-5 sqrt(g d) per t0 from zero: an infinite relative drift, but at rest
        verdicts, _ = criterion([(t / 10, 1e-8, 1e-6 * t / 10 - 1.8e-3) for t in range(0, 20001)])
        self.assertTrue(verdicts["u_x"]["static"] and verdicts["u_x"]["steady"])
        verdicts, _ = criterion([(t / 10, 1e-8, 2e-3) for t in range(0, 20001)])
        self.assertFalse(verdicts["u_x"]["static"])

    def test_when_a_bed_came_to_rest(self):
        # u_x decays as 0.1 exp(-t / 10): below 1e-3 from t = 10 ln 100 = 46.05 t0 (KE
        # = u^2 / 2 below 1e-5 from 10 ln(0.1 / 4.47e-3) = 31.1 t0: u_x decides); a kick at
        # 150 t0 restarts the clock; contacts still rattling (KE 2e-5, u_x 0) until 200 t0
        # hold it; a bed still moving at the end never came to rest
        decay = [(0.1 * k, 0.5 * (0.1 * math.exp(-0.01 * k)) ** 2, 0.1 * math.exp(-0.01 * k))
                 for k in range(3001)]
        self.assertAlmostEqual(FC.at_rest_since(decay), 46.1, places=6)
        kicked = [(t, ke, 0.01 if abs(t - 150.0) < 1e-9 else vx) for t, ke, vx in decay]
        self.assertAlmostEqual(FC.at_rest_since(kicked), 150.1, places=6)
        rattling = [(t, 2e-5 if t <= 200.0 else ke, vx) for t, ke, vx in decay]
        self.assertAlmostEqual(FC.at_rest_since(rattling), 200.1, places=6)
        self.assertIsNone(FC.at_rest_since(decay + [(300.1, 0.0, 0.002)]))

    def test_too_few_windows_are_refused(self):
        rows = history(lambda t: 1.0, noise=0.01)
        _, error = FC.thermo_criterion(rows, T_FROM, T_TO, 100.0, 0.005, 0.01)
        self.assertIn("need at least 4", error)


if __name__ == "__main__":
    unittest.main()


class DumpsVerdict(unittest.TestCase):
    """Criterion 2: a bed at rest by the thermo passes on its BVF and velocities, without
    its decaying KE; a flowing bed's KE counts; a resting bed whose velocity drifts fails."""
    def dumps(self, failing):
        tests = {name: {"steady": name not in failing} for name in ("bvf", "ke", "u_mean", "u_surface")}
        return {"steady": not failing, "tests": tests}

    def test_a_resting_beds_decaying_ke_does_not_count(self):
        at_rest = {"u_x": {"static": True}, "ke": {"static": True}}
        self.assertTrue(FC.dumps_verdict(at_rest, self.dumps({"ke"})))
        self.assertFalse(FC.dumps_verdict(at_rest, self.dumps({"ke", "u_mean"})))

    def test_a_flowing_beds_ke_counts(self):
        flowing = {"u_x": {"static": False}, "ke": {"static": True}}
        self.assertFalse(FC.dumps_verdict(flowing, self.dumps({"ke"})))
        self.assertTrue(FC.dumps_verdict(flowing, self.dumps(set())))
