"""vibrochute/reproduction.py's phase-resolution section on fabricated bulk series: a case
run again with 40 phase bins is shown beside the campaign's 8 at the same phases, with the
range over its own, and whether the two runs sampled the same state (the quantities the
binning cannot change); without such a run there is no section."""
import argparse
import csv
import math
import os
import shutil
import tempfile
import unittest

from vibrochute import reproduction
from vibrochute.layout import case_dir


def bulk(path, nphase, ab, ab_force=lambda p: 1.0, cd=None, extra=None):
    """bulk.csv of a case; with cd(phase), its C_over_D too (older outputs have none);
    extra: {column: function of the phase}, each with an SE of 0.1."""
    extra = extra or {}
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "bulk.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phase_bin", "phase", "A_over_B", "A_over_B_se", "A_over_B_force", "A_over_B_force_se"]
                   + (["C_over_D", "C_over_D_se"] if cd else []) + [x for n in extra for x in (n, n + "_se")])
        for k in range(nphase):
            p = k / nphase
            w.writerow([k, p, ab(p), 0.05, ab_force(p), 0.001] + ([cd(p), 0.02] if cd else [])
                       + [x for fn in extra.values() for x in (fn(p), 0.1)])


class Resolution(unittest.TestCase):
    def setUp(self):
        self.a = argparse.Namespace(scene_dir=tempfile.mkdtemp(prefix="vc-resolution-"), thetas="19",
                                    freqs="0.2", gamma="0.5", nphase="8")
        self.addCleanup(shutil.rmtree, self.a.scene_dir, True)

    def test_a_finer_run_is_shown_at_the_same_phases(self):
        # 8 phases miss at 3T/4 (0.5); 40 phases balance there (0.98) and miss only at
        # 0.725 (0.6), between the coarse run's bins
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "8"), 8, lambda p: 0.5 if p == 0.75 else 1.0)
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "40"), 40,
             lambda p: {0.75: 0.98, 0.725: 0.6}.get(round(p, 3), 1.0))
        text = "\n".join(reproduction.resolution_section(self.a))
        self.assertIn("| 0.75 | 0.5 +/- 0.05 | 0.98 +/- 0.05 | 1 +/- 0.001 |  |  |", text)  # no C/D written
        self.assertIn("0.6 (at 0.725) to 1 (at 0)", text)
        self.assertEqual(sum(line.startswith("| ") and "+/-" in line for line in text.splitlines()), 8)
        self.assertIn("8 phases: ? cycles; 40 phases: ? cycles", text)  # no bulk-cycle.csv here

    def test_the_tangential_balance_beside_the_normal_one(self):
        # C/D of both runs where their bulk.csv has it: at T/4 0.5 (8 phases) and 0.52 (40),
        # and the finer run's range
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "8"), 8, lambda p: 1.0, cd=lambda p: 0.5 if p == 0.25 else 1.0)
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "40"), 40, lambda p: 1.0,
             cd=lambda p: 0.52 if p == 0.25 else 1.4 if round(p, 3) == 0.775 else 1.0)
        text = "\n".join(reproduction.resolution_section(self.a))
        self.assertIn("| 0.25 | 1 +/- 0.05 | 1 +/- 0.05 | 1 +/- 0.001 | 0.5 +/- 0.02 | 0.52 +/- 0.02 |", text)
        self.assertIn("| 0.52 (at 0.25) to 1.4 (at 0.775) |", text)

    def test_the_runs_sampled_the_same_state_or_not(self):
        # snapshots at the same phase: BVF equal in both runs (chi^2 0), u_surface 3 SE
        # apart at every shared phase (chi^2 / 8 = 9); the finer run's extra phases and a
        # quantity only one run has are not compared
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "8"), 8, lambda p: 1.0,
             extra={"BVF": lambda p: 0.59, "u_surface": lambda p: 1.0, "BNS": lambda p: 10.0})
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "40"), 40, lambda p: 1.0,
             extra={"BVF": lambda p: 0.59 if round(p * 8, 9) % 1 == 0 else 0.7,
                    "u_surface": lambda p: 1.0 - 0.3 * math.sqrt(2)})
        text = "\n".join(reproduction.resolution_section(self.a))
        self.assertIn("| 19 deg, f = 0.2 | u_surface | 9 (n = 8) | " + ", ".join(["+3.0"] * 8) + " |", text)
        self.assertIn("|  | BVF | 0 (n = 8) |", text)
        self.assertNotIn("BNS", text.split("chi^2 / n |")[1])

    def cycle_means(self, n, u_surface, bvf=0.59):
        with open(os.path.join(case_dir(self.a.scene_dir, "19", "0.2", "0.5", str(n)), "bulk-cycle.csv"), "w") as f:
            f.write("cycles,u_surface,u_surface_se,BVF,BVF_se\n")
            f.write(f"30,{u_surface},0.01,{bvf},0.0001\n")

    def test_the_cycle_means_tell_one_state_from_two(self):
        for n in (8, 40):
            bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", str(n)), n, lambda p: 1.0)
        self.cycle_means(8, 1.0)
        self.cycle_means(40, 1.0 - 0.03 * math.sqrt(2))  # 3 combined SEs slower
        line = [x for x in reproduction.resolution_section(self.a) if x.startswith("- 19 deg")]
        self.assertEqual(len(line), 1)
        self.assertIn("u_surface 1 +/- 0.01 / 0.9576 +/- 0.01 (+3.0 SE); BVF 0.59 +/- 0.0001 / 0.59 +/- 0.0001 "
                      "(+0.0 SE): different states", line[0])
        self.cycle_means(40, 1.0 - 0.01 * math.sqrt(2))  # 1 SE: one state
        line = [x for x in reproduction.resolution_section(self.a) if x.startswith("- 19 deg")]
        self.assertIn("(+1.0 SE); BVF", line[0])
        self.assertIn("the same state within 2 SE", line[0])

    def test_no_finer_run_no_section(self):
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "8"), 8, lambda p: 1.0)
        self.assertEqual(reproduction.resolution_section(self.a), [])


if __name__ == "__main__":
    unittest.main()
