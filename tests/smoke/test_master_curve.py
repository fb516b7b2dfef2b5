"""The simple-shear cell (decks/in.shear.lammps, Debian's LAMMPS) that measures the
master-curve constants: its contact law is the chute's (a binary collision gives
LIGGGHTS' result: the same normal restitution, the same oblique rebound), its stresses
obey the analytic limits (Bagnold P ~ gammadot^2 well below jamming, a rate-independent
pressure well above it), and workflow/master_curve.py runs a small campaign end to end
without running a finished point twice."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import smokelib as S
from vibrochute import shear_point

DECKS = os.path.join(S.REPO, "decks")
V_IN = 0.5  # approach speed of in.collision


def collision(program, deck, offset):
    res = subprocess.run([program, "-in", os.path.join(DECKS, deck), "-var", "deckdir", DECKS,
                          "-var", "offset", str(offset), "-log", "none", "-echo", "none"],
                         capture_output=True, text=True, cwd=tempfile.gettempdir())
    out = res.stdout + res.stderr
    e = re.search(r"VC-RESULT restitution (\S+)", out)
    v = re.search(r"VC-RESULT sphere1 (\S+) (\S+) (\S+)", out)
    if not (e and v):
        raise AssertionError(f"{program} {deck}: no VC-RESULT lines:\n{out[-2000:]}")
    return float(e.group(1)), [float(x) for x in v.groups()]


def shear(out, phi, rate):
    os.makedirs(out, exist_ok=True)
    subprocess.run(["lmp", "-in", os.path.join(DECKS, "in.shear.lammps"), "-var", "deckdir", DECKS,
                    "-var", "outdir", out, "-var", "phi", str(phi), "-var", "rate", str(rate),
                    "-var", "strain", "3", "-var", "n_side", "6", "-log", os.path.join(out, "log.lammps"),
                    "-echo", "none", "-screen", "none"], check=True)
    return shear_point.analyse(os.path.join(out, "stress.txt"), transient=1.0)


class MasterCurve(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-master-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_same_contact_law_as_liggghts(self):
        for offset in (0.0, 0.4, 0.8):
            e_lig, v_lig = collision("liggghts", "in.collision", offset)
            e_lmp, v_lmp = collision("lmp", "in.collision.lammps", offset)
            if offset == 0.0:  # normal contact only: the same to round-off
                self.assertAlmostEqual(e_lmp / e_lig, 1.0, places=9)
            # velocities in units of V_IN, spin in units of 2 V_IN / d; the tangential
            # histories differ slightly (measured: up to 0.6 % of the spin scale)
            for a, b, scale in zip(v_lig, v_lmp, (V_IN, V_IN, 2 * V_IN)):
                self.assertLess(abs(a - b) / scale, 0.01, f"offset {offset}: {v_lig} vs {v_lmp}")

    def test_analytic_limits_of_the_shear_cell(self):
        slow = shear(os.path.join(self.tmp, "a"), 0.50, 0.5)
        fast = shear(os.path.join(self.tmp, "b"), 0.50, 1.0)
        self.assertAlmostEqual(fast["P"] / slow["P"] / 4.0, 1.0, delta=0.2)  # Bagnold
        dense_slow = shear(os.path.join(self.tmp, "c"), 0.63, 0.3)
        dense_fast = shear(os.path.join(self.tmp, "d"), 0.63, 1.0)
        self.assertAlmostEqual(dense_fast["P"] / dense_slow["P"], 1.0, delta=0.15)  # quasi-static
        for s in (slow, fast, dense_slow, dense_fast):
            self.assertTrue(0.1 < s["mu"] < 0.7, s)

    def test_campaign_end_to_end(self):
        out = os.path.join(self.tmp, "mc")
        cmd = [sys.executable, os.path.join(S.REPO, "workflow", "master_curve.py"), "--out", out,
               "--phis", "0.52 0.56 0.61 0.63", "--rates", "0.5 1.5", "--extra", "", "--strain", "2",
               "--transient", "0.5", "--n-side", "5", "--bootstrap", "5"]
        first = subprocess.run(cmd, capture_output=True, text=True)
        self.assertEqual(first.returncode, 0, first.stderr)
        with open(os.path.join(out, "master-curve.json")) as fh:
            summary = json.load(fh)
        self.assertEqual(summary["points"], 8)
        self.assertTrue(0.52 < summary["constants"]["phi_c"] < 0.63)
        self.assertGreater(os.path.getsize(os.path.join(out, "master-curve.png")), 5000)
        again = subprocess.run(cmd, capture_output=True, text=True)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(again.stderr.count("(done before)"), 8)
        bad = subprocess.run(cmd[:3] + [out, "--phis", "0.9", "--rates", "1", "--extra", ""],
                             capture_output=True, text=True)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("phi=0.9 outside the allowed 0.3 < phi < 0.7", bad.stderr)


if __name__ == "__main__":
    unittest.main()
