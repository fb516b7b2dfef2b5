"""The figure targets run on a pipeline case (smoke scene) and write non-empty PNGs,
after the case's profiles, momentum balance and bulk series."""
import os
import unittest

import smokelib as S

CASE = os.path.join(S.scene_dir(), "theta24", "f10-G0.5-n8", "vibrate")


class Plots(unittest.TestCase):
    def test_plots_of_a_case(self):
        S.make("plots", extra=["THETA=24", "FREQ=10", "CYCLES=3"])
        for name in ("profiles.csv", "balance.csv", "bulk.csv", "network.csv", "network_segments.csv",
                     "flowcurve.csv", "flowcurve_master.csv"):
            self.assertGreater(os.path.getsize(os.path.join(CASE, name)), 100, name)
        for name in ("velocity_phi.png", "stress.png", "balance.png", "bulk.png", "network.png",
                     "force_distribution.png", "flowcurve.png"):
            path = os.path.join(CASE, "plots", name)
            with open(path, "rb") as fh:
                head = fh.read(8)
            self.assertEqual(head, b"\x89PNG\r\n\x1a\n", name)
            self.assertGreater(os.path.getsize(path), 20000, f"{name} looks empty")


if __name__ == "__main__":
    unittest.main()
