"""Energy budget of the flow particles (decks/lib/energy.lig, workflow/energy_budget.py):
the kinetic energy change over every window equals the integrated power of gravity and
of the contact forces, the vibrating base does positive work, a static base none; and
the checker flags a budget that does not close."""
import json
import os
import shutil
import tempfile
import unittest

import smokelib as S

from vibrochute import energy as energy_budget

FLOW24 = os.path.join(S.scene_dir(), "theta24", "flow")
FLOW19 = os.path.join(S.scene_dir(), "theta19", "flow")


class EnergyBudget(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="vc-energy-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def budget(self, stage, name, *vars_):
        d = os.path.join(self.tmp, name)
        upstream = FLOW19 if "theta=19" in vars_ else FLOW24
        if "mode=mesh" in vars_:
            upstream = os.path.join(S.scene_dir("mesh"), "theta24", "flow")
        on = "energy_time=1" if stage == "flow" else "energy_cycles=1"
        args = [stage, "--dir", d, "--upstream", upstream, "--var", "contact_dumps=0", "--var", on]
        for v in vars_:
            args += ["--var", v]
        res = S.stage(*args)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(energy_budget.main([d]), 0)
        with open(os.path.join(d, "energy.json")) as fh:
            return json.load(fh)

    def test_flow_closes_and_the_static_base_does_no_work(self):
        s = self.budget("flow", "nv", "theta=24", "flow_time=10", "nv_sample_time=0")
        self.assertGreaterEqual(s["windows"], 8)
        # measured: 7e-6 of the injected energy at dt = t_c/50
        self.assertLess(abs(s["relative_residual"]), 1e-4)
        self.assertEqual(s["totals"]["base"], 0.0)
        self.assertGreater(s["totals"]["dissipated"], 0.0)

    def test_vibrated_base_injects_energy_and_the_budget_closes(self):
        s = self.budget("vibrate", "vib", "theta=24", "freq=0.5", "Gamma=0.5", "cycles=6")
        self.assertEqual(s["windows"], 5)  # one per period, the first has no start value
        self.assertLess(abs(s["relative_residual"]), 1e-4)  # measured 4e-6
        self.assertGreater(s["totals"]["base"], 0.0)  # measured 19 m g d over 5 periods

    def test_the_moving_plane_of_mode_mesh_is_counted(self):
        s = self.budget("vibrate", "mesh", "mode=mesh", "theta=24", "freq=0.5", "Gamma=0.5", "cycles=4")
        self.assertEqual(s["windows"], 3)
        self.assertLess(abs(s["relative_residual"]), 1e-4)  # measured 3e-6
        self.assertGreater(s["totals"]["base"], 0.0)  # measured 64 m g d over 3 periods

    def test_hard_landings_and_a_large_time_step_still_close(self):
        # Gamma = 1.2 g > g cos(19 deg): the bed lands hard once a cycle (measured 7e-5)
        s = self.budget("vibrate", "lift", "theta=19", "freq=1", "Gamma=1.2", "cycles=6")
        self.assertLess(abs(s["relative_residual"]), 1e-3)
        self.assertGreater(s["totals"]["base"], 0.0)
        # dt = t_c/5, allowed on purpose (measured 4e-6; worst window 3e-4)
        s = self.budget("flow", "dt", "theta=24", "flow_time=10", "nv_sample_time=0",
                        "dt_max=1e-3", "dt_override=1")
        self.assertLess(abs(s["relative_residual"]), 1e-3)

    def fake_stage(self, name, energy_txt):
        """A stage directory with dt = 1e-3 and the given energy.txt."""
        d = os.path.join(self.tmp, name)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "meta.json"), "w") as fh:
            json.dump({"dt": 1e-3}, fh)
        with open(os.path.join(d, "energy.txt"), "w") as fh:
            fh.write(energy_txt)
        return d

    def test_a_budget_that_does_not_close_is_flagged(self):
        # windows of 1000 steps = 1 t0: P_gravity 10, P_base 0, P_contact -10, so K must
        # stay put; the third window gains 0.5 from nowhere
        d = self.fake_stage("fake", "# Fix print output\n1000 10 0 -10 5\n2000 10 0 -10 5\n3000 10 0 -10 5.5\n")
        self.assertEqual(energy_budget.main([d, "--check"]), 1)
        with open(os.path.join(d, "energy.json")) as fh:
            s = json.load(fh)
        self.assertAlmostEqual(s["relative_residual"], 0.5 / 20)
        # the same with the kinetic energy constant closes
        d = self.fake_stage("fake", "1000 10 0 -10 5\n2000 10 0 -10 5\n3000 10 0 -10 5\n")
        self.assertEqual(energy_budget.main([d, "--check"]), 0)

    def test_a_malformed_line_names_the_file_and_line(self):
        d = self.fake_stage("bad", "1000 10 0 -10 5\n2000 ten 0 -10 5\n")
        with self.assertRaises(SystemExit) as ctx:
            energy_budget.main([d])
        self.assertIn("energy.txt:2", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
