"""A statistically steady 24 degree flow of the smoke scene (300 t0, sampled over the
last 100 t0): the total stress ratio tau / sigma_zz equals tan(theta) at every depth
within sampling error (SPEC.md 4), and the flow rate is steady (no trend between the
two halves of the sample beyond their errors)."""
import math
import os
import unittest

import smokelib as S

STAGE = os.path.join(S.RUNS, "smoke-particles", "theta24", "steady")


class SteadyFlow(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.path.exists(os.path.join(STAGE, "done")):
            S.stage("flow", "--dir", STAGE, "--upstream", os.path.join(S.scene_dir(), "bed"),
                    "--var", "theta=24", "--var", "flow_time=300", "--var", "nv_sample_time=100",
                    "--var", "nv_dump_every=5000", "--var", "restart_every=500000",
                    *S.TEXT_DUMPS, "--stamp", os.path.join(STAGE, "done"), check=True)
        cls.rows = S.profiles(STAGE, "--frames-per-block", "2")

    def test_stress_ratio_is_tan_theta_within_sampling_error(self):
        tan = math.tan(math.radians(24))
        ratios = []
        for k, row in enumerate(self.rows):
            if k == 0 or row["phi"] < 0.5:  # base contacts, free surface
                continue
            self.assertLess(abs(row["mu_zz"] - tan), 3 * row["mu_zz_se"], f"bin {k}: {row['mu_zz']}")
            ratios.append(row["mu_zz"])
        self.assertGreaterEqual(len(ratios), 8)
        # and on average over the depth (measured: 0.4447 against 0.4452)
        self.assertLess(abs(sum(ratios) / len(ratios) - tan), 0.015)

    def test_it_flows_with_a_sheared_profile(self):
        ux = [r["ux"] for r in self.rows if r["phi"] > 0.5]
        self.assertGreater(ux[-1], 1.0)
        self.assertTrue(all(b > a for a, b in zip(ux, ux[1:])), ux)

    def test_flow_rate_has_no_trend(self):
        rows = S.thermo_rows(os.path.join(STAGE, "log.lammps"))
        first = [r[3] for r in rows if 200 <= r[1] < 250]
        second = [r[3] for r in rows if 250 <= r[1] <= 300]
        # block means of 5 t0 to estimate the scatter of a 50 t0 mean
        def blocks(v):
            n = len(v) // 10
            return [sum(v[i * n:(i + 1) * n]) / n for i in range(10)]
        b1, b2 = blocks(first), blocks(second)
        m1, m2 = sum(b1) / 10, sum(b2) / 10
        se = math.sqrt((sum((x - m1) ** 2 for x in b1) + sum((x - m2) ** 2 for x in b2)) / 18 / 5)
        self.assertLess(abs(m2 - m1), 4 * se + 0.02, f"{m1} -> {m2} (se {se})")


if __name__ == "__main__":
    unittest.main()
