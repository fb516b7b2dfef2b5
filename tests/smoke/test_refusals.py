"""Bad parameters are refused before any step runs, naming the parameter and the
allowed range; an unstable time step stops the run with an error."""
import os
import subprocess
import unittest

import smokelib as S

FLOW = os.path.join(S.scene_dir(), "theta24", "flow")
BED = os.path.join(S.scene_dir(), "bed")


class Refusals(unittest.TestCase):
    def refused(self, stage, upstream, *vars_, expect):
        args = [stage, "--dir", os.path.join(S.RUNS, "refused", stage), "--upstream", upstream]
        for v in vars_:
            args += ["--var", v]
        res = S.stage(*args)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn(expect, res.stderr)
        self.assertFalse(os.path.exists(os.path.join(S.RUNS, "refused", stage, "log.lammps")))
        return res.stderr

    def test_frequency(self):
        self.refused("vibrate", FLOW, "freq=0", expect="parameter freq=0 must be > 0")
        self.refused("vibrate", FLOW, "freq=-1", expect="parameter freq=-1 must be > 0")

    def test_gamma(self):
        self.refused("vibrate", FLOW, "Gamma=-0.5", expect="parameter Gamma=-0.5 must be >= 0")

    def test_theta(self):
        for bad in ("0", "90", "95", "-3"):
            self.refused("flow", BED, f"theta={bad}", expect="must lie in 0 < theta < 90")

    def test_time_step_above_safe_fraction_of_contact_time(self):
        err = self.refused("flow", BED, "dt_max=5e-4", expect="parameter dt_max=5e-4 is above t_c/20")
        self.assertIn("dt_override=1", err)

    def test_unknown_mode(self):
        self.refused("vibrate", FLOW, "mode=shaker", expect="parameter mode='shaker' is not a vibration mode")

    def test_missing_restart(self):
        self.refused("vibrate", os.path.join(S.RUNS, "nowhere"), expect="input restart not found")

    def test_amplitude_larger_than_the_box_floor_allows(self):
        self.refused("vibrate", FLOW, "freq=0.05", expect="exceeds the room below the base")

    def test_seed_not_a_large_prime(self):
        for bad in ("15485861", "7919", "32452843"):
            self.refused("bed", os.path.join(S.scene_dir(), "base"), f"seed={bad}",
                         expect=f"parameter seed={bad} must be a prime > 10000")

    def test_not_a_number(self):
        self.refused("vibrate", FLOW, "cycles=many", expect="parameter cycles='many' is not a number")

    def test_nphase_must_be_whole(self):
        self.refused("vibrate", FLOW, "nphase=2.5", expect="parameter nphase=2.5 must be an integer >= 1")

    def test_derived_and_unknown_names(self):
        self.refused("flow", BED, "dt=0.01", expect="parameter dt is computed by the decks")
        self.refused("flow", BED, "dt=0.01", expect="set dt_max")
        self.refused("flow", BED, "thetta=24", expect="unknown parameter thetta")

    def test_a_case_is_checked_whole_before_its_first_stage(self):
        """make refuses a bad vibrate or flow parameter before the base is built."""
        runs = os.path.join(S.RUNS, "refused-case")
        for args, expect in ((["FREQ=0"], "parameter freq=0 must be > 0"),
                             (["THETA=95"], "parameter theta=95 must lie in 0 < theta < 90"),
                             (["VARS=dt=0.01"], "parameter dt is computed by the decks"),
                             (["VARS=nosuch=1"], "unknown parameter nosuch")):
            res = subprocess.run(["make", "-s", "simulate", "SCENE=smoke", "THETA=19", "FREQ=0.2", "NP=1",
                                  f"RUNS={runs}", *args], cwd=S.REPO, capture_output=True, text=True)
            self.assertNotEqual(res.returncode, 0, args)
            self.assertIn(expect, res.stderr, args)
            self.assertFalse(os.path.exists(os.path.join(runs, "smoke-particles", "base", "log.lammps")), args)

    def test_deck_refuses_on_its_own(self):
        """The decks check too, for users who call LIGGGHTS directly."""
        deck = os.path.join(S.REPO, "decks", "in.vibrate")
        for var, value, expect in (("freq", "-1", "VC-ERROR: parameter freq=-1 must be > 0"),
                                   ("Gamma", "-1", "VC-ERROR: parameter Gamma=-1 must be >= 0"),
                                   ("theta", "91", "VC-ERROR: parameter theta=91 must lie in"),
                                   ("dt_max", "1e-3", "VC-ERROR: parameter dt_max=1e-3 is above t_c/20")):
            res = subprocess.run(["stdbuf", "-o0", "liggghts", "-in", deck, "-log", "none",
                                  "-var", "deckdir", os.path.join(S.REPO, "decks"),
                                  "-var", var, value], capture_output=True, text=True)
            self.assertNotEqual(res.returncode, 0)
            self.assertIn(expect, res.stdout)
            self.assertNotIn("Setting up run", res.stdout)

    def test_unstable_time_step_stops_with_an_error(self):
        d = os.path.join(S.RUNS, "unstable")
        res = S.stage("flow", "--dir", d, "--upstream", BED, "--var", "theta=24",
                      "--var", "dt_max=3e-3", "--var", "dt_override=1", "--var", "flow_time=30",
                      "--var", "nv_sample_time=1", "--var", "nv_dump_every=100")
        self.assertEqual(res.returncode, 3, res.stderr)
        self.assertRegex(res.stderr, r"exceeds max_overlap|Lost atoms")
        self.assertFalse(os.path.exists(os.path.join(d, "final.restart")))


if __name__ == "__main__":
    unittest.main()
