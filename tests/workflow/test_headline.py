"""vibrochute/reproduction.py's headline table on fabricated stages: the vibrated surface
velocity over the NV control's is a ratio only over a flowing bed; over a bed at rest (the
19 degree NV control, u_surface about 1e-7) it is noise over noise and says so instead of
printing a ratio of millions."""
import argparse
import shutil
import tempfile
import unittest

from fabricate import finished_stage
from vibrochute import reproduction
from vibrochute.layout import case_dir, flow_dir


class Headline(unittest.TestCase):
    def setUp(self):
        root = tempfile.mkdtemp(prefix="vc-headline-")
        self.addCleanup(shutil.rmtree, root, True)
        self.a = argparse.Namespace(scene_dir=root, thetas="19", freqs="1", gamma="0.5", nphase="8")

    def row(self, nv_speed):
        finished_stage(flow_dir(self.a.scene_dir, "19"), 1, lambda k: nv_speed)
        # the vibrated bed flows at 4 x 0.25 = 1 at T/2, at 0.5 in the other phases
        finished_stage(case_dir(self.a.scene_dir, "19", "1", "0.5", "8"), 8, lambda k: 0.25 if k == 4 else 0.125)
        line = next(x for x in reproduction.headline_section(self.a, None) if x.startswith("| 19 | 1 |"))
        return [c.strip() for c in line.split("|")[1:-1]]

    def test_over_a_flowing_bed_a_ratio(self):
        r = self.row(0.125)  # NV u_surface 0.5
        self.assertTrue(r[4].startswith("2.000 +/- "), r)
        self.assertTrue(r[5].startswith(f"{(1 + 7 * 0.5) / 8 / 0.5:.3f} +/- "), r)  # cycle mean 0.5625

    def test_over_a_bed_at_rest_no_ratio(self):
        r = self.row(2.5e-8)  # NV u_surface 1e-7
        self.assertEqual(r[4:6], ["n/a (NV at rest)"] * 2, r)


if __name__ == "__main__":
    unittest.main()
