"""workflow/flow_history.py on fabricated flow stages: the logs of all attempts are read
in order (a later attempt wins at a step both hold), --until cuts the history at a time,
and the extrapolation is taken at the NV window before that time, not before flow_time;
a series without noise has no SE and is reported, not divided by zero; the flow check's
criterion over sliding windows finds when an approach u = 5 - 4 exp(-t / 300) first
changes by less than 0.5 % over 200 t0 (4 exp(-T / 300) (exp(2/3) - 1) / u < 0.005: the
window ending at T = 1600; 0.51 % at 1500), and a constant run at once."""
import json
import math
import os
import tempfile
import unittest

from vibrochute import flow_history as FH
from vibrochute.thermo import stage_thermo

HEADER = "Step time ke_pp vx_mean ovmax atoms\n"


def write_log(path, steps, vx_of_step):
    """A log with one thermo block: time = step / 10, KE = vx^2 / 2."""
    with open(path, "w") as fh:
        fh.write("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n" + HEADER)
        for s in steps:
            vx = vx_of_step(s)
            fh.write(f"{s} {s / 10:g} {0.5 * vx * vx:g} {vx:g} 0.001 100\n")
        fh.write("Loop time of 1 on 1 procs for 10 steps with 100 atoms\n")


class Thermo(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        # first attempt to step 500 (t = 50), the resumed one from step 400 (t = 40) to 1200
        write_log(os.path.join(self.dir, "log.lammps.1"), range(0, 501, 10), lambda s: 1.0)
        write_log(os.path.join(self.dir, "log.lammps"), range(400, 1201, 10), lambda s: 2.0)

    def test_later_attempt_wins_and_until_cuts(self):
        rows = stage_thermo(self.dir)
        self.assertEqual(rows[-1][0], 120.0)
        self.assertEqual([r[2] for r in rows if r[0] == 39.0], [1.0])
        self.assertEqual([r[2] for r in rows if r[0] == 45.0], [2.0])
        cut = stage_thermo(self.dir, until=100)
        self.assertEqual(cut[-1][0], 100.0)
        self.assertEqual(len(cut), 101)

    def test_extrapolation_at_the_window_before_until(self):
        with open(os.path.join(self.dir, "meta.json"), "w") as fh:
            json.dump({"params": {"flow_time": "3000", "nv_sample_time": "200"}}, fh)
        table = {float(t): (5.0 - 4.0 * 2.718281828 ** (-t / 300.0), 1.0) for t in range(10, 2501, 10)}
        lines, fit = FH.steadiness(table, self.dir, 200.0, until=2500.0)
        self.assertTrue(any("(t = 2300 t0)" in line for line in lines), lines)
        # the constant KE has a zero SE: reported as an exact slope, not a crash
        self.assertTrue(any(line.startswith("| KE") and "| exact |" in line for line in lines), lines)
        self.assertAlmostEqual(fit[0], 300.0, delta=30.0)
        lines, _ = FH.steadiness(table, self.dir, 200.0)
        self.assertTrue(any("(t = 2800 t0)" in line for line in lines), lines)


class PassTable(unittest.TestCase):
    def test_first_window_that_passes(self):
        approach = {float(t): (5.0 - 4.0 * math.exp(-t / 300.0), 0.5 * (5.0 - 4.0 * math.exp(-t / 300.0)) ** 2)
                    for t in range(10, 2001, 10)}
        constant = {float(t): (5.0, 12.5) for t in range(10, 2001, 10)}
        lines = FH.pass_section(approach, constant, "other", 100.0, 200.0, 10.0)
        rows = {l.split("|")[1].strip(): l.split("|") for l in lines if l.startswith("| ") and "-" in l.split("|")[1]}
        self.assertEqual(rows["800-1000"][4].strip(), "fails")
        self.assertEqual(rows["1300-1500"][4].strip(), "fails")
        for window in ("1400-1600", "1600-1800", "1800-2000"):
            self.assertEqual(rows[window][4].strip(), "passes", window)
        first = next(l for l in lines if l.startswith("- this run:"))
        self.assertTrue(first.startswith("- this run: first passes over the window ending at 1600 t0;"), first)
        other = next(l for l in lines if l.startswith("- other:"))
        # the constant run: ten back-to-back windows from 200 t0, all at 5
        self.assertIn("first passes over the window ending at 200 t0; the 10 back-to-back 200 t0 windows "
                      "ending at 200 t0 and after have mean u_x 5, scattered by 0.00%", other)


if __name__ == "__main__":
    unittest.main()
