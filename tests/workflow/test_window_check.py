"""vibrochute.stage_report.window_check: whether the window a case was judged on passes
chutepost steady's equivalence test at the scene's tolerance, both for a steady.json
the equivalence test wrote (its own per-series verdicts) and for one the earlier test
wrote (slope within 2.5 SE or change below the tolerance), judged on its numbers: the
change's SE is relative_drift / t, a kinetic energy's tolerance twice the velocities'."""
import os
import unittest

from vibrochute import reproduction
from vibrochute.stage_report import window_check


def old_test(drift, t, slope_sign=1.0):
    return {"relative_drift": drift, "t": t, "slope": slope_sign * 1e-3, "steady": True}


class WindowCheck(unittest.TestCase):
    def test_a_trend_the_scatter_hid_fails(self):
        # the 19 degree case vibrated from the creeping bed at f = 0.1: u_surface +14 % at
        # 1.7 SE passed the earlier test; the change is beyond a 10 % tolerance
        verdict = {"criteria": {"rel_tol": 0.005}, "tests": {"u_surface": old_test(0.1385, 1.725)}}
        failing = window_check(verdict, 0.1)
        self.assertEqual([f[0] for f in failing], ["u_surface"])
        self.assertAlmostEqual(failing[0][2], 0.1385 / 1.725)
        # a change within the tolerance whose SE is not is no pass either
        verdict["tests"]["u_surface"] = old_test(0.05, 0.4)
        self.assertEqual(len(window_check(verdict, 0.1)), 1)

    def test_energy_has_twice_the_tolerance_and_the_sign_is_the_slopes(self):
        verdict = {"criteria": {"rel_tol": 0.005},
                   "tests": {"ke": old_test(0.008, 3.0), "u_mean": old_test(0.006, 3.0, -1.0),
                             "bvf": old_test(0.001, 1.0)}}
        failing = window_check(verdict, 0.005)
        self.assertEqual(len(failing), 1)
        name, drift, se, tol = failing[0]
        self.assertEqual(name, "u_mean")
        self.assertAlmostEqual(drift, -0.006)
        self.assertAlmostEqual(tol, 0.005)

    def test_the_equivalence_tests_own_verdicts_stand_at_its_tolerance(self):
        # written by the test in force at the same tolerance: its verdict, which knows
        # the at-rest bounds the relative numbers alone do not (a bed at rest: u ~ 1e-5),
        # even where its drift is null (a mean of 0)
        at_rest = {"relative_drift": 0.7, "relative_drift_se": 0.2, "se_inflation": 1.1, "tolerance": 0.1,
                   "t": 3.4, "slope": 1e-7, "steady": True, "at_rest": True}
        zero = dict(at_rest, relative_drift=None, relative_drift_se=None)
        verdict = {"criteria": {"rel_tol": 0.1}, "tests": {"u_mean": at_rest, "u_surface": zero}}
        self.assertEqual(window_check(verdict, 0.1), [])
        # at another tolerance it is judged on the relative numbers
        self.assertEqual(len(window_check(verdict, 0.005)), 2)
        # the first equivalence test's verdicts (no se_inflation: an absolute floor, no
        # cap) are not trusted: a BVF change of 5 % it passed at 10 % fails the cap
        first = {"relative_drift": 0.05, "relative_drift_se": 0.001, "tolerance": 0.1, "t": 50.0,
                 "slope": 1e-4, "steady": True}
        self.assertEqual(len(window_check({"criteria": {"rel_tol": 0.1}, "tests": {"bvf": first}}, 0.1)), 1)

    def test_the_volume_fractions_tolerance_is_capped_and_an_unknown_se_fails(self):
        verdict = {"criteria": {"rel_tol": 0.005}, "tests": {"bvf": old_test(0.02, 10.0)}}
        self.assertEqual(window_check(verdict, 0.1)[0][3], 0.005)  # 2 % beyond the 0.5 % cap
        verdict["tests"]["bvf"] = old_test(0.001, 0.0)
        self.assertEqual(window_check(verdict, 0.1), [("bvf", 0.001, None, 0.005)])
        verdict["tests"]["bvf"] = {"relative_drift": None, "slope": 0.0, "t": 0.0, "steady": False}
        self.assertEqual(len(window_check(verdict, 0.1)), 1)

    def test_the_paper_scenes_tolerance_is_per_angle(self):
        from vibrochute.reproduction import steady_tolerance
        self.assertEqual(steady_tolerance("paper", "19"), 0.1)
        self.assertEqual(steady_tolerance("paper", "24"), 0.005)

    def test_no_tolerance_no_equivalence_test(self):
        self.assertIsNone(window_check({"tests": {"u_mean": old_test(0.5, 1.0)}}, 0))



class ApproachCells(unittest.TestCase):
    """reproduction.py's cells of the approach table from these verdicts."""

    def test_both_velocities_signed_or_at_rest(self):
        got = {"drifts": {"u_mean": (-0.0309, 0.0773), "u_surface": "at rest"}, "window_from": 240.0}
        self.assertEqual(reproduction.drift_cell(got), "u_mean -3.09% +/- 7.73%; u_surface at rest "
                                                       "(window from 240 t0)")
        # the window's end, blocks and halves' means: what the drift sums up
        got.update(window_end=489.4, window_blocks=13, block_time=20.0, halves={"u_mean": (0.355, 0.3352)})
        self.assertEqual(reproduction.drift_cell(got), "u_mean -3.09% +/- 7.73%; u_surface at rest "
                                                       "(window from 240 t0, 13 blocks of 20 t0 (the last at "
                                                       "489.4 t0); means of its halves: u_mean 0.355 then 0.3352)")

    def test_the_window_is_read_from_the_block_series(self):
        # steady.csv's blocks (every 20 t0) and a verdict whose window starts at block 3:
        # the blocks shown every 100 t0 and the last; the window 60-180 t0, 7 blocks, and
        # its halves (3 and 4 blocks) as the drift sees them
        import json
        import tempfile
        from vibrochute.stage_report import approach
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "steady.csv"), "w") as fh:
                fh.write("cycle,time,u_surface,u_mean,bvf,ke\n")
                for k in range(10):
                    fh.write(f"{k},{20.0 * k},{1.0 + 0.1 * k},{0.5 + 0.01 * k},0.6,0.1\n")
            with open(os.path.join(d, "steady.json"), "w") as fh:
                json.dump({"steady": True, "from_index": 3, "from_first_time": 60.0, "block_time": 20.0,
                           "tests": {"u_mean": {"slope": 0.01, "relative_drift": 0.1, "relative_drift_se": 0.02}}}, fh)
            got = approach(d)
        self.assertEqual([t for t, _, _ in got["series"]], [0.0, 100.0, 180.0])
        self.assertEqual((got["window_from"], got["window_end"], got["window_blocks"]), (60.0, 180.0, 7))
        lo, hi = got["halves"]["u_surface"]
        self.assertAlmostEqual(lo, 1.4)   # blocks 3-5
        self.assertAlmostEqual(hi, 1.75)  # blocks 6-9

    def test_a_failure_says_what_is_above_the_tolerance(self):
        self.assertEqual(reproduction.failure("u_mean", 0.0984, 0.1458, 0.1),
                         "u_mean +9.84% +/- 14.58% (SE above the tolerance 10.00%)")
        self.assertEqual(reproduction.failure("u_surface", 0.006, 0.0028, 0.005),
                         "u_surface +0.60% +/- 0.28% (change above the tolerance 0.50%)")
        self.assertIn("change above and SE above", reproduction.failure("ke", 0.3, 0.3, 0.2))
        self.assertIn("not known", reproduction.failure("ke", None, 0.1, 0.2))

    def test_the_findings_name_the_cases_sampled_from_a_rejected_window(self):
        # paper scene: 24 degrees at 0.5 %; u_surface +0.6 % +/- 0.28 % passed the
        # earlier test (slope within 2.5 SE: 2.1) and fails the test in force; the same
        # drift at 19 degrees (10 %) passes; a case not steady is no sample at all
        import argparse
        import json
        import tempfile
        from vibrochute.layout import case_dir
        with tempfile.TemporaryDirectory() as scene:
            a = argparse.Namespace(scene="paper", scene_dir=scene, thetas="19 24", freqs="0.2 1",
                                   gamma="0.5", nphase="8")
            for theta, f, steady in (("19", "0.2", True), ("24", "0.2", True), ("24", "1", False)):
                d = case_dir(scene, theta, f, "0.5", "8")
                os.makedirs(d)
                with open(os.path.join(d, "steady.csv"), "w") as fh:
                    fh.write("cycle,time,u_surface,u_mean,bvf,ke\n0,0,1,1,0.6,0.1\n1,20,1,1,0.6,0.1\n")
                with open(os.path.join(d, "steady.json"), "w") as fh:
                    json.dump({"steady": steady, "from_index": 0, "criteria": {"rel_tol": 0.005},
                               "tests": {"u_surface": old_test(0.006, 0.006 / 0.0028)}}, fh)
            text = reproduction.rejected_windows(a)
            self.assertIn("The rows of 24 deg, f = 0.2 (u_surface +0.60% +/- 0.28% (change above the "
                          "tolerance 0.50%)) rest on a sample window", text)
            self.assertNotIn("19 deg", text)
            self.assertNotIn("f = 1", text)
            a.thetas = "19"
            self.assertEqual(reproduction.rejected_windows(a), "")

    def test_a_case_judged_again_whose_profiles_average_from_the_earlier_start(self):
        # judged again by the test in force (steady from 40 t0 at 24 degrees' 0.5 %) after
        # its dumps were gone: the profiles average from 20 t0, the earlier test's start,
        # a window whose u_surface changed by 0.6 %; the blocks from 40 t0 are 1 % faster
        import argparse
        import json
        import tempfile
        from vibrochute.layout import case_dir
        with tempfile.TemporaryDirectory() as scene:
            a = argparse.Namespace(scene="paper", scene_dir=scene, thetas="24", freqs="0.2",
                                   gamma="0.5", nphase="8")
            d = case_dir(scene, "24", "0.2", "0.5", "8")
            os.makedirs(d)
            now = {"relative_drift": 0.001, "relative_drift_se": 0.001, "se_inflation": 1.0, "tolerance": 0.005,
                   "t": 1.0, "slope": 1e-4, "steady": True}
            files = {"steady.csv": "cycle,time,u_surface,u_mean,bvf,ke\n0,20,0.98,1,0.6,0.1\n1,40,0.99,1,0.6,0.1\n"
                                   "2,60,0.99,1,0.6,0.1\n",
                     "steady.json": {"steady": True, "from_index": 1, "from_first_time": 40.0,
                                     "criteria": {"rel_tol": 0.005}, "tests": {"u_surface": now}},
                     "steady-earlier.json": {"steady": True, "from_first_time": 20.0, "criteria": {"rel_tol": 0.005},
                                             "tests": {"u_surface": old_test(0.006, 0.006 / 0.0028)}},
                     "profiles.json": {"first_step": 200000, "last_step": 700000},
                     "meta.json": {"dt": 1e-4}}
            for name, content in files.items():
                with open(os.path.join(d, name), "w") as fh:
                    fh.write(content if isinstance(content, str) else json.dumps(content))
            text = reproduction.rejected_windows(a)
            self.assertIn("The rows of 24 deg, f = 0.2 (sampled from 20 t0, steady by the test in force from 40 t0; "
                          "the sampled window by steady-earlier.json: u_surface +0.60% +/- 0.28% (change above the "
                          "tolerance 0.50%); the mean surface velocity from the steady start differs from the "
                          "sample's by +0.34%) rest on", text)
            row = [line for line in reproduction.approach_section(a) if line.startswith("| 24 deg, f = 0.2")][0]
            self.assertIn("passes (tolerance 0.50%); the profiles average from 20 t0, 20 t0 earlier: a window "
                          "it does not pass |", row)
            # profiles from the steady start on: nothing to say
            with open(os.path.join(d, "profiles.json"), "w") as fh:
                json.dump({"first_step": 400000, "last_step": 700000}, fh)
            self.assertEqual(reproduction.rejected_windows(a), "")


if __name__ == "__main__":
    unittest.main()
