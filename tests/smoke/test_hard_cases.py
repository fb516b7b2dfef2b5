"""Hard cases (issue 5's stability list, the cheap ones): each runs and stays within its
bounds, or is stopped with a message that names the problem; never silent garbage."""
import os
import shutil
import tempfile
import unittest

import smokelib as S

BED = os.path.join(S.scene_dir(), "bed")
FLOW19 = os.path.join(S.scene_dir(), "theta19", "flow")


class HardCases(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-hard-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_gamma_above_g_cos_theta_lifts_the_bed_and_stays_bounded(self):
        # Gamma = 1.2 g > g cos(19 deg) = 0.95 g: the bed leaves the base once a cycle
        d = os.path.join(self.tmp, "lift")
        res = S.stage("vibrate", "--dir", d, "--upstream", FLOW19, "--var", "theta=19",
                      "--var", "freq=1", "--var", "Gamma=1.2", "--var", "cycles=2", *S.TEXT_DUMPS)
        self.assertEqual(res.returncode, 0, res.stderr)
        rows = S.thermo_rows(os.path.join(d, "log.lammps"))
        self.assertLess(max(r[4] for r in rows), 0.05)  # largest overlap, d
        self.assertEqual({r[5] for r in rows}, {rows[0][5]})  # no atom lost

    def test_time_step_near_the_stability_limit_runs(self):
        # dt = 1e-3 = t_c / 5 (allowed on purpose): stable for this stiffness
        d = os.path.join(self.tmp, "dt")
        res = S.stage("flow", "--dir", d, "--upstream", BED, "--var", "theta=24",
                      "--var", "dt_max=1e-3", "--var", "dt_override=1", "--var", "flow_time=5",
                      "--var", "nv_sample_time=1", "--var", "nv_dump_every=500")
        self.assertEqual(res.returncode, 0, res.stderr)
        rows = S.thermo_rows(os.path.join(d, "log.lammps"))
        self.assertLess(max(r[4] for r in rows), 0.05)

    def test_contacts_too_soft_are_stopped_with_the_overlap(self):
        # kn = 100: the bed's weight squeezes contacts by more than 5 % of d
        d = os.path.join(self.tmp, "soft")
        res = S.stage("flow", "--dir", d, "--upstream", BED, "--var", "theta=10", "--var", "kn=100",
                      "--var", "gamman=5", "--var", "gammat=2.5",
                      "--var", "flow_time=5", "--var", "nv_sample_time=1", "--var", "nv_dump_every=500")
        self.assertEqual(res.returncode, 3, res.stderr)
        self.assertIn("exceeds max_overlap=0.05", res.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "final.restart")))


if __name__ == "__main__":
    unittest.main()
