"""vibrochute/preset_compare.py on fabricated campaigns: a preset's vibrated case is
compared with the reference's over the whole cycle (cycle means of u_surface, u_mean and
BVF, profile differences over every phase and depth bin), not at phase 0 alone: a fast
case equal to the reference at phase 0 and 10 % faster at the other seven phases differs
by 7/8 x 10 % = 8.75 % in its means and by sqrt(7/8) x 10 % = 9.35 % rms in u_x. And a
preset that loses the dilation differs although its BVF is within 3 % of the reference's:
the vibration effects are held to 3 % of the reference's effect."""
import argparse
import os
import shutil
import tempfile
import unittest

from fabricate import finished_stage as stage
from vibrochute import preset_compare

NPHASE = 8


class PresetCompare(unittest.TestCase):
    def setUp(self):
        self.runs = tempfile.mkdtemp(prefix="vc-presets-")
        self.addCleanup(shutil.rmtree, self.runs, True)
        for preset, faster in (("", 1.0), ("-fast", 1.1)):
            root = os.path.join(self.runs, f"paper-particles{preset}", "theta24")
            stage(os.path.join(root, "flow"), 1, lambda k: 1.0)
            stage(os.path.join(root, f"f10-G0.5-n{NPHASE}", "vibrate"), NPHASE,
                  lambda k, x=faster: 1.0 if k == 0 else x)
        self.a = argparse.Namespace(runs=self.runs, scene="paper", mode="particles", presets="fast",
                                    cases="24:0 24:10", gamma="0.5", nphase=str(NPHASE), window_scatter="none")

    def row(self, label):
        line = next(l for l in preset_compare.table(self.a) if l.startswith(f"| fast | {label} |"))
        return [c.strip() for c in line.split("|")[1:-1]]

    def test_a_vibrated_case_is_compared_over_the_cycle(self):
        r = self.row("24 deg, f = 10")
        self.assertTrue(r[2].startswith("+8.75 %"), r)   # u_surface, cycle mean
        self.assertTrue(r[3].startswith("+8.75 %"), r)   # u_mean, cycle mean
        self.assertTrue(r[4].startswith("+0.00 %"), r)   # BVF
        self.assertTrue(r[5].startswith("+8.75 +/-"), r)  # u_surface effect over its NV control
        self.assertTrue(r[7].startswith("9.35 %"), r)    # u_x, rms over phases and depths
        self.assertTrue(r[8].startswith("0.00 %"), r)    # sigma_zz
        self.assertIn("differs: u_surface, u_mean, u_surface effect", r[13])
        self.assertEqual(r[14], "0-200 / 0-200")  # what each side's profiles averaged, t0
        # over the t0 both sampled: these fabricated stages' meta.json lacks what it needs,
        # said in the cell with the file (the rest of the table stands)
        self.assertRegex(r[15], r"^n/a: .*paper-particles-fast/.*/meta.json: expected vibration.period_steps")

    def test_a_sample_begun_before_the_steady_start_is_said(self):
        # the preset's case judged again by the test in force: steady from 50 t0, its
        # profiles still from 0 (the earlier start); its blocks 0.9 before 50 t0, 1 after
        import json
        d = os.path.join(self.runs, "paper-particles-fast", "theta24", f"f10-G0.5-n{NPHASE}", "vibrate")
        with open(os.path.join(d, "steady.json"), "w") as fh:
            json.dump({"steady": True, "from_first_time": 50.0}, fh)
        with open(os.path.join(d, "steady.csv"), "w") as fh:
            fh.write("cycle,time,u_surface,u_mean,bvf,ke\n0,0,0.9,1,0.6,1\n1,50,1.0,1,0.6,1\n2,100,1.0,1,0.6,1\n")
        r = self.row("24 deg, f = 10")
        self.assertIn("preset: sampled from 0 t0, 50 t0 before its steady start, the mean u_surface from the "
                      "steady start +3.45%", r[13])
        self.assertNotIn("reference: sampled", r[13])

    def test_an_nv_flow_has_its_one_bin(self):
        r = self.row("24 deg, NV")
        self.assertTrue(r[2].startswith("+0.00 % (+0.0 SE)"), r)
        self.assertEqual(r[13], "agrees")

    def test_a_preset_that_loses_the_dilation_differs(self):
        # the reference's bed dilates by 0.012 under vibration, the preset's by 0.002: its
        # BVF is 1.8 % above the reference's (within 3 %), its dilation a sixth of it
        for preset, bvf in (("", 0.555), ("-fast", 0.565)):
            d = os.path.join(self.runs, f"paper-particles{preset}", "theta24", f"f10-G0.5-n{NPHASE}", "vibrate")
            shutil.rmtree(d)
            stage(d, NPHASE, lambda k: 1.0, bvf)
        r = self.row("24 deg, f = 10")
        self.assertTrue(r[4].startswith("+1.80 %"), r)
        self.assertEqual(r[6], "-0.0020 +/- 0.0001 / -0.0120 +/- 0.0001", r)
        self.assertEqual(r[13].split(" (")[0], "differs: BVF change", r)


    def test_a_lower_bound_se_is_marked(self):
        # the reference's vibrated BVF: no blocking plateau (its SE a lower bound), so the
        # BVF difference's count of SEs is an upper bound and the BVF change's SE is >=
        d = os.path.join(self.runs, "paper-particles", "theta24", f"f10-G0.5-n{NPHASE}", "vibrate")
        shutil.rmtree(d)
        stage(d, NPHASE, lambda k: 1.0, 0.555, bvf_plateau=0)
        r = self.row("24 deg, f = 10")
        self.assertRegex(r[4], r"^\+[0-9.]+ % \(at most [0-9.]+ SE\)$")
        self.assertRegex(r[6], r"^[-+0-9.]+ \+/- [0-9.]+ / [-+0-9.]+ \+/- >=[0-9.]+$")
        self.assertNotIn("at most", r[2])  # u_surface's SE is the blocks' own
        self.assertNotIn(">=", self.row("24 deg, NV")[2])
        # the dilation differs (the preset's 0.002 against 0.012) on that lower-bound SE:
        # said so beside the verdict; u_surface, on the blocks' own SE, is not so marked
        self.assertIn("BVF change (on a lower-bound SE)", r[13])
        self.assertIn("u_surface effect,", r[13])

    def test_two_beds_at_rest_are_shown_not_divided(self):
        # two static NV beds (u_surface 4e-6 and -2e-6): a relative difference would be
        # -300 %; the cell shows both velocities, the verdict agrees (both at rest)
        for preset, speed in (("", -5e-7), ("-fast", 1e-6)):
            d = os.path.join(self.runs, f"paper-particles{preset}", "theta24", "flow")
            shutil.rmtree(d)
            stage(d, 1, lambda k, x=speed: x)
        r = self.row("24 deg, NV")
        self.assertEqual(r[2], "both at rest: 4e-06 / -2e-06 (g d)^1/2", r)
        self.assertTrue(r[3].startswith("both at rest: "), r)
        self.assertEqual(r[4], "+0.00 % (beds at rest: no sampling error)", r)  # BVF: no SE count
        self.assertEqual(r[7], "both at rest", r)
        self.assertEqual(r[8], "0.00 % (beds at rest: no sampling error)", r)
        self.assertEqual(r[13], "agrees")

    def test_one_bed_at_rest_is_a_difference(self):
        # a preset whose bed stays at rest against a reference that flows: a number, not
        # "both at rest", and it differs
        d = os.path.join(self.runs, "paper-particles-fast", "theta24", "flow")
        shutil.rmtree(d)
        stage(d, 1, lambda k: 1e-6)
        r = self.row("24 deg, NV")
        self.assertTrue(r[2].startswith("-100.00 %"), r)
        self.assertIn("differs: u_surface, u_mean", r[13])


if __name__ == "__main__":
    unittest.main()
