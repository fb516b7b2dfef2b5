"""FLOW_TIME=auto (workflow/auto_flow.py): a static 19 degree bed is steady after its
first flow_time and gets its stamp; a 24 degree flow still accelerating is continued
chunk by chunk, the dumps of the last window found not steady kept and older ones
deleted, every check kept, until --max
stops it with exit 5 and no stamp."""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import smokelib as S

BED = os.path.join(S.scene_dir(), "bed")


def auto(stage_dir, theta, *extra):
    cmd = [sys.executable, os.path.join(S.REPO, "workflow", "auto_flow.py"), "--chutepost", S.CHUTEPOST,
           "--dir", stage_dir, "--upstream", BED, "--scene", "smoke", "--mpirun", S.SERIAL,
           "--var", f"theta={theta}", *S.TEXT_DUMPS, "--stamp", os.path.join(stage_dir, "done"), *extra]
    return subprocess.run(cmd, capture_output=True, text=True)


class AutoFlow(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-autoflow-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_static_bed_is_steady_at_once(self):
        d = os.path.join(self.tmp, "theta19", "flow")
        res = auto(d, 19, "--chunk", "1", "--max", "22")  # the smoke scene's flow_time: 20 t0
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("steady over the last NV window at flow_time 20 t0", res.stderr)
        self.assertTrue(os.path.exists(os.path.join(d, "done")))
        self.assertNotIn("extended_from", S.load_meta(d))
        # make findings does not check it again (flow-check.json: done in findings.mk)
        self.assertGreaterEqual(os.path.getmtime(os.path.join(d, "flow-check.json")),
                                os.path.getmtime(os.path.join(d, "done")))

    def test_accelerating_flow_is_continued_until_max(self):
        d = os.path.join(self.tmp, "theta24", "flow")
        res = auto(d, 24, "--chunk", "1", "--max", "6", "--var", "flow_time=4", "--var", "nv_sample_time=1",
                   "--var", "nv_dump_every=2000")
        self.assertEqual(res.returncode, 5, res.stderr)
        self.assertIn("not steady at flow_time 6 t0 and --max 6 reached", res.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "done")))
        meta = S.load_meta(d)
        self.assertEqual(meta["final_step"], 60000)
        self.assertEqual(meta["extended_from"], ["4", "5"])
        self.assertEqual(S.dump_steps(d), list(range(50000, 60001, 2000)))
        # the window 4-5 t0 (the last found not steady) kept, the window 3-4 t0 deleted
        self.assertEqual(glob.glob(os.path.join(d, "dumps.before*")), [os.path.join(d, "dumps.before50000")])
        for t in (4, 5, 6):
            self.assertTrue(os.path.exists(os.path.join(d, f"flow-check.t{t}.md")), t)


if __name__ == "__main__":
    unittest.main()
