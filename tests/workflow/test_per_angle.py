"""Per-angle scene defaults (NAME@THETA in workflow/scenes/NAME.vars): the paper scene's
24 degree NV flow starts warm from the steady profile of the run from rest and runs 500
t0 before its first flow check (FLOW_TIME=auto, chunks of 250 t0: the route measured to
pass at 750 t0); the 19 degree flow runs 300 t0 from rest (its creep passes the check
there); other angles start from rest with the scene's flow_time; --var still
wins; a key whose angle is not a number is refused."""
import os
import subprocess
import unittest

from vibrochute.layout import ROOT
from vibrochute.params import BadParameter, per_angle, resolve_params

PROFILE = "docs/measured/paper-24-nv-3000/profiles.csv"


class PerAngle(unittest.TestCase):
    def test_the_paper_scene_at_24_degrees(self):
        p = resolve_params("paper", "reference", {"theta": "24"})
        self.assertEqual((p["flow_init"], p["flow_time"]), (PROFILE, "500"))
        self.assertTrue(os.path.exists(os.path.join(ROOT, PROFILE)))
        self.assertFalse(any("@" in k for k in p))  # nothing of it reaches the decks

    def test_the_paper_scene_at_19_degrees(self):
        # its bed creeps: the flow check passes it at 300 t0 from rest, not 3000
        p = resolve_params("paper", "reference", {"theta": "19"})
        self.assertEqual((p.get("flow_init"), p["flow_time"]), (None, "300"))

    def test_other_angles_keep_the_scene_defaults(self):
        for theta in ("19.5", "24.5", "23"):
            p = resolve_params("paper", "reference", {"theta": theta})
            self.assertNotIn("flow_init", p, theta)
            self.assertEqual(p["flow_time"], "3000", theta)
        self.assertEqual(resolve_params("paper", "reference", {"theta": "24.0"})["flow_time"], "500")

    def test_an_override_wins(self):
        p = resolve_params("paper", "reference", {"theta": "24", "flow_init": "rest", "flow_time": "3000"})
        self.assertEqual((p["flow_init"], p["flow_time"]), ("rest", "3000"))

    def test_a_key_without_an_angle_is_refused(self):
        with self.assertRaisesRegex(BadParameter, "flow_time@steep: expected NAME@THETA"):
            per_angle({"flow_time@steep": "1"}, "24")

    def test_make_runs_the_paper_flows_until_steady_in_chunks_of_250(self):
        out = subprocess.run(["make", "-n", "-C", ROOT, "--no-print-directory", "flow", "SCENE=paper",
                              "THETAS=24", "RUNS=/tmp/vc-no-such-runs"], capture_output=True, text=True).stdout
        self.assertIn("workflow/auto_flow.py", out)
        self.assertIn("--chunk 250", out)
        out = subprocess.run(["make", "-n", "-C", ROOT, "--no-print-directory", "flow", "SCENE=smoke",
                              "THETAS=24", "RUNS=/tmp/vc-no-such-runs"], capture_output=True, text=True).stdout
        self.assertNotIn("workflow/auto_flow.py", out)


if __name__ == "__main__":
    unittest.main()
