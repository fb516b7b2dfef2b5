"""vibrochute/reproduction.py's section on the same stages from another start, on
fabricated stage folders: each stage of both scene directories beside the other, with the
difference in combined SEs; a stage of the campaign's alone is left out, one of the
other's alone shown with the campaign's state, and without --other-start there is no
section. And the figure section removes an earlier report's figure whose run is gone."""
import argparse
import csv
import json
import os
import shutil
import tempfile
import unittest
from unittest import mock

from vibrochute import reproduction
from vibrochute.layout import case_dir, flow_dir


def stage(path, kind, ran_t0, u_surface, bvf, vib_from="nv"):
    """A finished stage folder: meta.json, its done stamp and a bulk-cycle.csv (u_mean
    half the surface velocity; SEs 0.01 and 0.001)."""
    os.makedirs(path, exist_ok=True)
    meta = {"stage": kind, "status": "done", "final_step": round(ran_t0 / 1e-4), "dt": 1e-4,
            "params": {"dt_max": 1e-4, "vib_from": vib_from}}
    with open(os.path.join(path, "meta.json"), "w") as f:
        json.dump(meta, f)
    open(os.path.join(path, "done"), "w").close()
    with open(os.path.join(path, "bulk-cycle.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["cycles", "u_surface", "u_surface_se", "u_mean", "u_mean_se", "BVF", "BVF_se"])
        w.writerow([25, u_surface, 0.01, u_surface / 2, 0.01, bvf, 0.001])


class OtherStart(unittest.TestCase):
    def setUp(self):
        root = tempfile.mkdtemp(prefix="vc-other-start-")
        self.addCleanup(shutil.rmtree, root, True)
        self.a = argparse.Namespace(scene_dir=os.path.join(root, "campaign"), thetas="19", freqs="0.1 10",
                                    gamma="0.5", nphase="8", other_start=os.path.join(root, "creep"),
                                    other_start_label="from the creeping bed")

    def test_each_stage_beside_the_other(self):
        # the campaign's NV bed at rest after 600 t0, the other's creeping at 300 t0;
        # f = 0.1 flows at 0.62 from either start (+0.0 SE), f = 10 at 0.05 against 0.2
        # (-10.6 SE: sqrt(2) x 0.01 combined); f = 10's bulk-cycle.csv missing from neither
        stage(flow_dir(self.a.scene_dir, "19"), "flow", 600, 0.0, 0.5964)
        stage(flow_dir(self.a.other_start, "19"), "flow", 300, 0.17, 0.5964)
        for d, u in ((self.a.scene_dir, 0.05), (self.a.other_start, 0.2)):
            stage(case_dir(d, "19", "0.1", "0.5", "8"), "vibrate", 300, 0.62, 0.594)
            stage(case_dir(d, "19", "10", "0.5", "8"), "vibrate", 200, u, 0.596)
        lines = reproduction.other_start_section(self.a, None)
        text = "\n".join(lines)
        self.assertIn("from the creeping bed", lines[0])
        self.assertIn("| 19 deg, NV control | from rest, 600 t0 run / from rest, 300 t0 run | 0 +/- 0.01 / 0.17 +/- 0.01 (-12.0 SE) |",
                      text)
        self.assertIn("| 19 deg, f = 0.1 | from NV, 300 t0 run / from NV, 300 t0 run | 0.62 +/- 0.01 / 0.62 +/- 0.01 (+0.0 SE) |", text)
        self.assertIn("| 19 deg, f = 10 | from NV, 200 t0 run / from NV, 200 t0 run | 0.05 +/- 0.01 / 0.2 +/- 0.01 (-10.6 SE) |", text)

    def test_a_stage_of_one_side_only(self):
        # the other's f = 10 before the campaign's has run: shown alone, the campaign's said
        # not run
        stage(flow_dir(self.a.scene_dir, "19"), "flow", 600, 0.0, 0.5964)
        stage(flow_dir(self.a.other_start, "19"), "flow", 300, 0.17, 0.5964)
        stage(case_dir(self.a.scene_dir, "19", "0.1", "0.5", "8"), "vibrate", 300, 0.62, 0.594)
        stage(case_dir(self.a.other_start, "19", "10", "0.5", "8"), "vibrate", 200, 0.2, 0.596)
        # and the other's f = 0.1 finished without post-processing: said so, no crash
        stage(case_dir(self.a.other_start, "19", "0.1", "0.5", "8"), "vibrate", 300, 0.6, 0.594)
        os.remove(os.path.join(case_dir(self.a.other_start, "19", "0.1", "0.5", "8"), "bulk-cycle.csv"))
        rows = [x for x in reproduction.other_start_section(self.a, None) if x.startswith("| 19 deg")]
        self.assertEqual([r.split(" | ")[0] for r in rows],
                         ["| 19 deg, NV control", "| 19 deg, f = 0.1", "| 19 deg, f = 10"])
        self.assertIn("not post-processed (the other's)", rows[1])
        rows = [rows[0], rows[2]]
        self.assertIn("| 19 deg, f = 10 | not run / from NV, 200 t0 run |", rows[1])
        self.assertIn("/ from NV, 200 t0 run | / 0.2 +/- 0.01 | / 0.1 +/- 0.01 | / 0.596 +/- 0.001 |", rows[1])

    def test_no_other_start_no_section(self):
        self.a.other_start = None
        self.assertEqual(reproduction.other_start_section(self.a, None), [])


class VerdictsByStart(unittest.TestCase):
    def test_only_decided_differences_of_findings_measured_from_both_starts(self):
        # both starts' findings computed alike (stubbed here): a consistent / not consistent
        # pair is listed; a pair with an undecided side is counted apart; a finding not
        # measured from one start, or alike from both, is not a difference
        u = "undecided"
        rows = {"campaign": [("19", "NV: the bed is static", "", "", "consistent"),
                             ("19", "at f = 10 nearly static", "", "", "consistent"),
                             ("19", "f = 1: A/B close to 1", "", "", u),
                             ("19", "f = 1: stress ratio about the same", "", "", "consistent"),
                             ("19", "faster as f falls", "", "", "not consistent")],
                "other": [("19", "NV: the bed is static", "", "", "not consistent"),
                          ("19", "at f = 10 nearly static", "", "", "not consistent"),
                          ("19", "f = 1: A/B close to 1", "", "", "consistent"),
                          ("19", "f = 1: stress ratio about the same", "", "", "consistent"),
                          ("19", "faster as f falls", "", "", "not measured")]}
        a = argparse.Namespace(scene_dir="campaign", other_start="other")
        with mock.patch.object(reproduction, "findings_of", lambda d, a, s: argparse.Namespace(rows=rows[d])):
            lines = reproduction.verdicts_by_start(a, None)
        self.assertEqual([x for x in lines if x.startswith("| 19 |")],
                         ["| 19 | NV: the bed is static | consistent | not consistent |",
                          "| 19 | at f = 10 nearly static | consistent | not consistent |"])
        self.assertIn("1 more differ only by an undecided verdict on one side (the data of one start neither "
                      "show nor exclude the finding): 19 deg f = 1: A/B close to 1 (campaign undecided / other start consistent).",
                      "\n".join(lines))
        rows["other"] = rows["campaign"]
        with mock.patch.object(reproduction, "findings_of", lambda d, a, s: argparse.Namespace(rows=rows[d])):
            self.assertIn("No finding measured from both starts", reproduction.verdicts_by_start(a, None)[0])


class Figures(unittest.TestCase):
    def test_a_figure_whose_run_is_gone_is_removed(self):
        # an earlier report's 19 degree Fig. 4 (its case being run again) and the 24 degree
        # Fig. 9 whose plot exists: the first is removed and said not run, the second copied
        root = tempfile.mkdtemp(prefix="vc-figures-")
        self.addCleanup(shutil.rmtree, root, True)
        a = argparse.Namespace(scene_dir=os.path.join(root, "campaign"), gamma="0.5", nphase="8", freqs="0.1 10")
        plots = os.path.join(case_dir(a.scene_dir, "24", "0.1", "0.5", "8"), "plots")
        os.makedirs(plots)
        with open(os.path.join(plots, "velocity_phi.png"), "wb") as f:
            f.write(b"png 24")
        figdir = os.path.join(root, "reproduction")
        os.makedirs(figdir)
        with open(os.path.join(figdir, "fig4-19-velocity_phi.png"), "wb") as f:
            f.write(b"an old 19 degree figure")
        lines, written = reproduction.figure_section(a, [], figdir, "reproduction")
        text = "\n".join(lines)
        self.assertEqual(len(os.listdir(figdir)), 2)  # removed only once the report is written
        reproduction.remove_stale_figures(figdir, written)
        self.assertEqual(sorted(os.listdir(figdir)), ["fig9-24-velocity_phi.png"])
        self.assertIn("![figure 9](reproduction/fig9-24-velocity_phi.png)", text)
        self.assertIn("### Figure 4 (19 deg, f = 0.1)\n\nStudy:", text)
        self.assertRegex(text, r"### Figure 4 \(19 deg, f = 0.1\)\n\nStudy: [^\n]*\n\nOurs: the case has not finished")


if __name__ == "__main__":
    unittest.main()
