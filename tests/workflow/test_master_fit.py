"""The master-curve fit and shear-point analysis (vibrochute/master_fit.py,
shear_point.py; workflow/master_curve.py's arguments) without LAMMPS: the fit recovers the master-curve constants
that synthetic points were made with (exactly without noise, within their noise with
it), the stress statistics are block means, a clustered shear is told from a homogeneous
one, and bad input names file and line."""
import math
import os
import shutil
import tempfile
import unittest

import numpy as np

import master_curve as MC
from vibrochute import master_fit as F
from vibrochute import shear_point as P

HERE = os.path.dirname(os.path.abspath(__file__))

TRUE = {"phi_c": 0.59, "a_qs": 0.1, "a_int": 0.3, "b": 0.12}


def synthetic(noise=0.0, seed=104395301):
    """P^ on the master curve at the grid of the default campaign (rates 0.03-3)."""
    rng = np.random.default_rng(seed)
    phi, g_hat = np.meshgrid([0.50, 0.54, 0.56, 0.57, 0.58, 0.585, 0.595, 0.60, 0.61, 0.62, 0.64],
                             np.array([0.03, 0.3, 1.0, 3.0]) * math.sqrt(P.RHO_P / 2e5))
    phi, g_hat = phi.ravel(), g_hat.ravel()
    dphi = np.abs(phi - TRUE["phi_c"])
    g_star = g_hat / dphi ** (4 / 3)
    P_star = F.master(g_star, phi > TRUE["phi_c"], TRUE["a_qs"], TRUE["a_int"], TRUE["b"])
    P_hat = P_star * dphi ** (2 / 3) * np.exp(noise * rng.standard_normal(phi.size))
    return {"phi": phi, "P_hat": P_hat, "g_hat": g_hat}


class MasterFit(unittest.TestCase):
    def grid(self):
        return np.arange(0.503, 0.637, 0.0005)

    def test_master_curve_asymptotes(self):
        g = np.array([1e-6, 1e6])
        below = F.master(g, np.array([False, False]), 0.1, 0.3, 0.12)
        self.assertAlmostEqual(below[0] / (0.12 ** 2 * 1e-12), 1.0, places=5)  # inertial b^2 g*^2
        self.assertAlmostEqual(below[1] / (0.3 * 1e3), 1.0, places=3)          # intermediate
        above = F.master(g, np.array([True, True]), 0.1, 0.3, 0.12)
        self.assertAlmostEqual(above[0], 0.1, places=3)                         # quasi-static a_QS

    def test_exact_points_give_the_constants_back(self):
        best = F.fit(synthetic(), self.grid())
        self.assertAlmostEqual(best["phi_c"], TRUE["phi_c"], delta=0.00026)
        for k in ("a_qs", "a_int", "b"):
            self.assertAlmostEqual(best[k] / TRUE[k], 1.0, delta=0.01, msg=k)
        self.assertLess(best["misfit"], 1e-6)

    def test_noisy_points_within_their_errors(self):
        pts = synthetic(noise=0.05)
        best = F.fit(pts, self.grid())
        se, n = F.bootstrap(pts, np.arange(0.503, 0.637, 0.001), 25)
        self.assertGreater(n, 20)
        for k in TRUE:
            self.assertLess(abs(best[k] - TRUE[k]), 3 * se[k] + 1e-3 * TRUE[k], k)
        # phi_c off by 0.005 collapses worse
        self.assertGreater(F.misfit_at(pts, best["phi_c"] + 0.005, best), best["misfit"])
        self.assertGreater(F.misfit_at(pts, best["phi_c"] - 0.005, best), best["misfit"])


class StressFile(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-mcfit-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write(self, lines):
        path = os.path.join(self.tmp, "stress.txt")
        with open(path, "w") as fh:
            fh.write("# Time-averaged data for fix sample\n# TimeStep v_gamma v_P v_tau\n")
            fh.write("".join(lines))
        return path

    def test_block_means_after_the_transient(self):
        # strain 0..3 in steps of 0.01; P = 100 before strain 1 (left out), then 10 + (k % 2)
        lines = [f"{k} {0.01 * k:.2f} {100 if k < 100 else 10 + k % 2} {5 if k < 100 else 3}\n"
                 for k in range(301)]
        stats = P.analyse(self.write(lines), transient=1.0)
        self.assertEqual(stats["samples"], 201)
        self.assertAlmostEqual(stats["P"], 10.5, delta=0.01)
        self.assertAlmostEqual(stats["tau"], 3.0, places=9)
        self.assertAlmostEqual(stats["mu"], np.mean([3 / (10 + k % 2) for k in range(100, 301)]), delta=1e-3)
        self.assertLess(stats["P_se"], 0.01)

    def test_bad_line_names_file_and_line(self):
        path = self.write(["0 0 1 2\n", "100 1.0 3\n"])
        with self.assertRaises(SystemExit) as ctx:
            P.analyse(path, transient=0.5)
        self.assertIn(f"{path}:4: expected 4 columns", str(ctx.exception))

    def test_too_short_a_run_is_refused(self):
        path = self.write([f"{k} {0.1 * k:.1f} 1 1\n" for k in range(12)])
        with self.assertRaises(SystemExit) as ctx:
            P.analyse(path, transient=1.0)
        self.assertIn("2 samples after strain 1.0, expected at least 16", str(ctx.exception))

    def profile(self, densities):
        """profile.txt with snapshots every 500 steps (rate 1, dt 1e-3: 0.5 strain each)."""
        path = os.path.join(self.tmp, "profile.txt")
        with open(path, "w") as fh:
            fh.write("# Chunk-averaged data\n# Timestep Number-of-chunks Total-count\n")
            for k in range(1, 9):
                fh.write(f"{1000 + 500 * k} {len(densities)} 100\n")
                for i, rho in enumerate(densities):
                    y = (i + 0.5) / len(densities)
                    fh.write(f"  {i + 1} {y} 20 {10 * (y - 0.5)} {rho}\n")
        return path

    def test_homogeneous_and_clustered_shear(self):
        flat = P.analyse_profile(self.profile([1.0, 1.01, 0.99, 1.0, 1.0]), 1000, 1e-3, 1.0, 1.0)
        self.assertLess(flat["density_cv"], 0.01)
        self.assertAlmostEqual(flat["profile_r2"], 1.0, places=9)
        self.assertTrue(flat["homogeneous"])
        band = P.analyse_profile(self.profile([1.2, 1.1, 0.8, 0.9, 1.0]), 1000, 1e-3, 1.0, 1.0)
        self.assertGreater(band["density_cv"], P.MAX_DENSITY_CV)
        self.assertFalse(band["homogeneous"])

    def test_bad_profile_line_names_file_and_line(self):
        path = self.profile([1.0, 1.0, 1.0])
        with open(path, "a") as fh:
            fh.write("  1 0.5 20 3\n")
        with self.assertRaises(SystemExit) as ctx:
            P.analyse_profile(path, 1000, 1e-3, 1.0, 1.0)
        self.assertIn(f"{path}:35:", str(ctx.exception))

    def test_missing_lammps_is_named(self):
        with self.assertRaises(SystemExit) as ctx:
            MC.main(["--out", self.tmp, "--phis", "0.6", "--rates", "1", "--extra", "",
                    "--lmp", os.path.join(self.tmp, "no-lmp")])
        self.assertIn("expected Debian's LAMMPS", str(ctx.exception))

    def test_extra_points(self):
        self.assertEqual(MC.extra_points("0.62:0.03 0.64:1"), [(0.62, 0.03), (0.64, 1.0)])
        with self.assertRaises(SystemExit) as ctx:
            MC.extra_points("0.62-0.03")
        self.assertIn("expected phi:rate", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
