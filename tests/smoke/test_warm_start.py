"""FLOW_INIT through workflow/stage.py on the smoke bed: a profile start gives the flow
particles its u_x(z) before the first step (the first thermo row moves at the profile's
speed, a start from rest does not), and is the flow's identity by the u_x(z) it gave:
the same file under another name, with the one it ran from gone (another machine), is the
same start; an edited file, bagnold or rest are refused; a finished stage is not run
again."""
import os
import shutil
import tempfile
import unittest

import smokelib as S
from vibrochute.thermo import loop_totals

BED = os.path.join(S.scene_dir(), "bed")
# about the smoke bed's height (300 particles on 6 x 4 d): a Bagnold-like u_x(z)
PROFILE = "phase_bin,z_mid,ux,phi\n" + "".join(
    f"0,{z + 0.5},{2.0 * (1 - (1 - (z + 0.5) / 11) ** 1.5):.6f},0.58\n" for z in range(11))


def written(path, text):
    with open(path, "w") as fh:
        fh.write(text)
    return path


class WarmStart(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-warm-")
        self.dir = os.path.join(self.tmp, "theta24", "flow")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def flow(self, *extra):
        return S.stage("flow", "--dir", self.dir, "--upstream", BED, "--var", "theta=24",
                       "--var", "flow_time=3", "--var", "nv_sample_time=1", *S.TEXT_DUMPS, *extra)

    def first_vx(self):
        rows = S.thermo_rows(os.path.join(self.dir, "log.lammps"))
        return next(r for r in rows if r[0] > 0)[3]  # step, time, ke_pp, vx_mean

    def test_a_profile_start_and_its_identity(self):
        first = written(os.path.join(self.tmp, "first.csv"), PROFILE)
        res = self.flow("--var", f"flow_init={first}")
        self.assertEqual(res.returncode, 0, res.stderr)
        meta = S.load_meta(self.dir)
        self.assertEqual(meta["warm_start"]["kind"], "profile")
        self.assertEqual(meta["warm_start"]["file"], first)
        self.assertGreater(self.first_vx(), 0.5)  # the profile's mean is about 1.2
        steps = loop_totals(self.dir)[2]
        self.assertEqual(steps, meta["final_step"])

        copy = written(os.path.join(self.tmp, "copy.csv"), PROFILE)
        os.remove(first)
        res = self.flow("--var", f"flow_init={copy}")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(loop_totals(self.dir)[2], steps)  # not run again: no step taken

        edited = written(os.path.join(self.tmp, "edited.csv"), PROFILE.replace("0,5.5,", "0,5.5,9"))
        for init, says in ((edited, "whose u_x.z. differs"), ("bagnold", "now asked for flow_init=bagnold"),
                           ("rest", "now asked for flow_init=rest")):
            res = self.flow("--var", f"flow_init={init}", "--var", "flow_init_us=1")
            self.assertEqual(res.returncode, 2, (init, res.stderr))
            self.assertRegex(res.stderr, says)

    def test_from_rest_the_bed_starts_still(self):
        res = self.flow()
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertNotIn("warm_start", S.load_meta(self.dir))
        self.assertLess(abs(self.first_vx()), 0.1)


if __name__ == "__main__":
    unittest.main()
