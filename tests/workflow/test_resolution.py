"""vibrochute/reproduction.py's phase-resolution section on fabricated bulk series: a case
run again with 40 phase bins is shown beside the campaign's 8 at the same phases, with the
range over its own, and the C/D finding judged at both resolutions; without such a run
there is no section."""
import argparse
import csv
import math
import os
import shutil
import tempfile
import unittest

from vibrochute import reproduction
from vibrochute.layout import case_dir
from test_findings import stage  # tests/workflow: the findings' fabricated stages


def bulk(path, nphase, ab, ab_force=lambda p: 1.0, cd=None):
    """bulk.csv of a case; with cd(phase), its C_over_D too (older outputs have none)."""
    os.makedirs(path, exist_ok=True)
    with open(os.path.join(path, "bulk.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["phase_bin", "phase", "A_over_B", "A_over_B_se", "A_over_B_force", "A_over_B_force_se"]
                   + (["C_over_D", "C_over_D_se"] if cd else []))
        for k in range(nphase):
            w.writerow([k, k / nphase, ab(k / nphase), 0.05, ab_force(k / nphase), 0.001]
                       + ([cd(k / nphase), 0.02] if cd else []))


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
        self.assertIn("| 0.52 to 1.4 |", text)

    def full_stages(self, freq, cd8, cd40):
        """The NV control and the case in 8 and 40 phases with every output the findings
        read (test_findings' fabricated stages); cdN(phase): C/D of the N-phase run."""
        stage(os.path.join(self.a.scene_dir, "theta19", "flow"), 1, lambda p: 10.0, lambda p: 0.59, lambda p: 0.0)
        for n, cd in ((8, cd8), (40, cd40)):
            stage(case_dir(self.a.scene_dir, "19", freq, "0.5", str(n)), n, lambda p: 10.0, lambda p: 0.592,
                  lambda p: 1 + 0.5 * math.sin(2 * math.pi * (p - 0.25)), bulk_ab=(1.0, 0.01),
                  cd=lambda k, n=n, cd=cd: cd(k / n))

    def test_the_findings_are_judged_at_both_resolutions(self):
        # a dip at T/4 and a peak at 3T/4 narrower than the campaign's bins: 8 phases see
        # only half of each (not consistent), 40 phases the rigid bed's 0.47 and 1.53
        self.full_stages("0.2", lambda p: {0.25: 0.75, 0.75: 1.25}.get(p, 1.0),
                         lambda p: {0.25: 0.48, 0.75: 1.52}.get(round(p, 3), 1.0))
        lines = reproduction.resolution_section(self.a)
        self.assertIn("| finding | 8 phases | 40 phases |", lines)
        cd = [line for line in lines if line.startswith("| f = 0.2: tangential balance C/D")]
        self.assertEqual(len(cd), 1)
        self.assertRegex(cd[0], r"\| not consistent: [^|]*T/4 0.75 \+/- 0.0\d+, 3T/4 1.25 \+/- 0.0\d+ \| "
                                r"consistent: [^|]*T/4 0.48 \+/- 0.0\d+, 3T/4 1.52 \+/- 0.0\d+ \|$")
        # every finding of the case has a row, judged on both runs
        self.assertIn("| f = 0.2: A/B close to 1 | consistent: ", "\n".join(lines))
        self.assertNotIn("not judged", "\n".join(lines))

    def test_the_findings_of_f_10_make_no_tangential_claim(self):
        # 19 degrees, f = 10: the bed is nearly static, no C/D claimed at either resolution
        self.a.freqs = "10"
        self.full_stages("10", lambda p: 1.0, lambda p: 1.0)
        text = "\n".join(reproduction.resolution_section(self.a))
        self.assertIn("| f = 10: A/B close to 1 |", text)
        self.assertNotIn("tangential", text)

    def test_no_finer_run_no_section(self):
        bulk(case_dir(self.a.scene_dir, "19", "0.2", "0.5", "8"), 8, lambda p: 1.0)
        self.assertEqual(reproduction.resolution_section(self.a), [])


if __name__ == "__main__":
    unittest.main()
