"""vibrochute/reproduction.py's headline statements on fabricated findings: a bed the
study calls static that creeps here is said to be where its vibrated cases start from;
a bed found static is not."""
import argparse
import os
import shutil
import tempfile
import unittest

from vibrochute import reproduction


def finding(verdict):
    return {"angle": "19", "finding": "NV: the bed is static", "measured": "u_surface = 0.17 +/- 0.02",
            "verdict": verdict}


class Statements(unittest.TestCase):
    def setUp(self):
        self.a = argparse.Namespace(scene_dir=tempfile.mkdtemp(prefix="vc-statements-"), thetas="19 24")
        self.addCleanup(shutil.rmtree, self.a.scene_dir, True)

    def text(self, verdict):
        return "\n".join(reproduction.statements_section(self.a, [finding(verdict)]))

    def test_a_creeping_bed_is_the_start_of_its_cases(self):
        text = self.text("not consistent")
        self.assertIn("| 19 deg is static without vibration | NV: the bed is static | u_surface = 0.17", text)
        self.assertIn("The 19 deg bed did not come to rest without vibration, so its vibrated cases "
                      "started from the NV state start from a slowly creeping bed", text)
        self.assertIn("- 19 deg NV control: not run.", text)

    def test_the_tally_keeps_the_studys_statements_apart_from_spec_8s_extensions(self):
        # 24 degrees, f = 0.1 (the study's) and f = 0.2 (SPEC 8's "the same at f = 0.2")
        rows = [{"angle": "24", "finding": f"f = {f}: phi lower than NV over the cycle", "measured": "",
                 "verdict": v} for f, v in (("0.1", "consistent"), ("0.2", "not consistent"))]
        tally = [x for x in reproduction.statements_section(self.a, [finding("undecided")] + rows)
                 if x.startswith("The study's own")]
        self.assertEqual(tally, ["The study's own statements above: 1 consistent, 1 undecided; SPEC 8's "
                                 "extensions of them (rows in brackets): 1 not consistent."])

    def test_a_static_bed_needs_no_such_note(self):
        self.assertNotIn("did not come to rest", self.text("consistent"))

    def test_the_findings_are_the_runs_not_an_older_findings_csv(self):
        # a findings.csv that says the 19 degree bed is static, written before its runs
        # went (here: before they were removed): the report computes the findings itself
        with open(os.path.join(self.a.scene_dir, "findings.csv"), "w") as fh:
            fh.write("angle,finding,measured,criterion,verdict\n"
                     "19,NV: the bed is static,u_surface = 0.001,< 0.05,consistent\n")
        a = argparse.Namespace(scene_dir=self.a.scene_dir, thetas="19", freqs="0.1", gamma="0.5", nphase="8")
        rows = reproduction.campaign_findings(a, None)
        static = [r for r in rows if r["finding"] == "NV: the bed is static"]
        self.assertEqual([r["verdict"] for r in static], ["not measured"])
        self.assertEqual(set(rows[0]), {"angle", "finding", "measured", "criterion", "verdict"})


if __name__ == "__main__":
    unittest.main()
