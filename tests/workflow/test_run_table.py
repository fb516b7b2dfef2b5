"""The run tables' start column (vibrochute/reproduction.py run_row): a vibrated case
says which state it started from (the NV flow, or a neighbouring frequency's case, whose
transient it is meant to shorten) beside its cycles; a flow says rest or its warm start,
and a flow check passed only because a creep's slope is within its (wide) error says so."""
import json
import os
import shutil
import tempfile
import unittest

from vibrochute import reproduction

LOG = "Loop time of 36.0 on 1 procs for 1000 steps with 2000 atoms\n"


def stage_dir(root, name, meta):
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "meta.json"), "w") as fh:
        json.dump(dict(meta, status="done"), fh)
    with open(os.path.join(d, "done"), "w"):
        pass
    with open(os.path.join(d, "log.lammps"), "w") as fh:
        fh.write(LOG)
    return d


def vibrate(root, name, vib_from=None):
    params = {"dt_max": "1e-4", "freq": "0.2", "nphase": "8"}
    if vib_from is not None:
        params["vib_from"] = vib_from
    d = stage_dir(root, name, {"stage": "vibrate", "final_step": 150000, "dt": 1e-4, "params": params,
                               "vibration": {"period_steps": 50000}})
    with open(os.path.join(d, "steady.json"), "w") as fh:
        json.dump({"steady": True, "from_first_time": 4.0}, fh)
    # the profiles' frames (steps of 1e-4 t0): a sample begun at 5 t0, later than the
    # steady start (a case resumed from a packed state samples from its first dump)
    with open(os.path.join(d, "profiles.json"), "w") as fh:
        json.dump({"first_step": 50000, "last_step": 150000}, fh)
    return d


class RunTable(unittest.TestCase):
    def setUp(self):
        self.root = tempfile.mkdtemp(prefix="vc-runtable-")
        self.addCleanup(shutil.rmtree, self.root, True)

    def row(self, d):
        line, wall, atom_steps, finished = reproduction.run_row("case", d)
        self.assertTrue(finished)
        self.assertEqual((wall, atom_steps), (36.0, 2e6))
        return line

    def test_a_case_from_its_nv_flow(self):
        for name, vib_from in (("unset", None), ("nv", "nv")):
            self.assertIn("| vibrate | from NV; 3 cycles run | 15 | steady from 4 t0, sampled 5-15 t0 |", self.row(vibrate(self.root, name, vib_from)))

    def test_a_case_from_a_neighbour_names_it(self):
        self.assertIn("| vibrate | from f = 0.1; 3 cycles run |", self.row(vibrate(self.root, "f", "0.1")))
        # VIB_FROM=0.2-n8 (the same case at 8 phase bins, say)
        self.assertIn("| vibrate | from f = 0.2, 8 phases; 3 cycles run |", self.row(vibrate(self.root, "fn", "0.2-n8")))

    def test_a_case_judged_by_the_earlier_steady_test_says_so(self):
        # its tests without se_inflation: the slope test before the equivalence test
        d = vibrate(self.root, "earlier")
        tests = {"u_mean": {"steady": True, "relative_drift": 0.002, "t": 1.0}}
        with open(os.path.join(d, "steady.json"), "w") as fh:
            json.dump({"steady": True, "from_first_time": 4.0, "tests": tests}, fh)
        self.assertIn("| steady from 4 t0, sampled 5-15 t0 (earlier test) |", self.row(d))
        tests["u_mean"]["se_inflation"] = 1.2
        with open(os.path.join(d, "steady.json"), "w") as fh:
            json.dump({"steady": True, "from_first_time": 4.0, "tests": tests}, fh)
        self.assertIn("| steady from 4 t0, sampled 5-15 t0 |", self.row(d))

    def test_a_case_from_a_neighbouring_frequency(self):
        self.assertIn("| vibrate | from f = 0.1; 3 cycles run |", self.row(vibrate(self.root, "from01", "0.1")))

    def test_a_flow_from_a_warm_start(self):
        d = stage_dir(self.root, "flow", {"stage": "flow", "final_step": 1000, "dt": 1e-4, "params": {"dt_max": "1e-4"},
                                          "warm_start": {"kind": "bagnold"}})
        self.assertIn("| flow | bagnold | 0.1 | not checked |", self.row(d))


    def test_a_creep_passed_within_its_error_is_not_called_steady(self):
        d = stage_dir(self.root, "creep", {"stage": "flow", "final_step": 1000, "dt": 1e-4, "params": {"dt_max": "1e-4"}})

        def check(drift, slope_over_se):
            ux = {"relative_drift": drift, "tolerance": 0.005, "slope_over_se": slope_over_se, "se_inflation": 7.9,
                  "static": False, "mean": 0.08}
            with open(os.path.join(d, "flow-check.json"), "w") as fh:
                json.dump({"steady": True, "window": [100, 300], "thermo": {"u_x": ux, "ke": dict(ux)}}, fh)
            return self.row(d)
        self.assertIn("| flow | rest | 0.1 | steady within its error only |", check(0.25, 1.2))
        self.assertIn("| flow | rest | 0.1 | steady |", check(0.002, 1.2))
        # KE drifting beyond its tolerance while u_x does not: the same
        with open(os.path.join(d, "flow-check.json")) as fh:
            record = json.load(fh)
        record["thermo"]["ke"].update(relative_drift=0.05, tolerance=0.01)
        with open(os.path.join(d, "flow-check.json"), "w") as fh:
            json.dump(record, fh)
        self.assertIn("| flow | rest | 0.1 | steady within its error only |", self.row(d))

class OtherResolutions(unittest.TestCase):
    def test_a_case_run_at_another_phase_resolution_is_costed_beside_the_campaigns(self):
        import argparse
        from vibrochute.layout import case_dir
        root = tempfile.mkdtemp(prefix="vc-runtable-")
        self.addCleanup(shutil.rmtree, root, True)
        for n in ("8", "40"):
            vibrate(os.path.dirname(case_dir(root, "19", "0.1", "0.5", n)), "vibrate", "0.1-n8" if n == "40" else None)
        a = argparse.Namespace(thetas="19", freqs="0.1 0.2", gamma="0.5", nphase="8")
        self.assertEqual([(f, n) for f, n, _ in reproduction.other_resolutions(a, root, "19")], [("0.1", "40")])
        lines = reproduction.runs_section(a, root, "Runs")
        self.assertTrue(any(x.startswith("| 19 deg, f = 0.1 (40 phases) | vibrate | from f = 0.1, 8 phases;")
                            for x in lines), lines)
        # both cases' loop times (36 s each) in the total
        self.assertIn("All stages: 0.02 h of LIGGGHTS loop time", "\n".join(lines))

    def test_a_presets_nv_controls_are_told_below_its_table(self):
        import argparse
        root = tempfile.mkdtemp(prefix="vc-runtable-")
        self.addCleanup(shutil.rmtree, root, True)
        d = stage_dir(os.path.join(root, "theta24"), "flow", {"stage": "flow", "final_step": 5000000, "dt": 1e-4,
                                                              "params": {"dt_max": "1e-4"}})
        with open(os.path.join(d, "flow-check.json"), "w") as fh:
            json.dump({"window": [300, 500], "steady": True,
                       "thermo": {"u_x": {"mean": 11.4, "relative_drift": -0.0039}}}, fh)
        a = argparse.Namespace(thetas="24", freqs="0.2", gamma="0.5", nphase="8")
        told = [x for x in reproduction.runs_section(a, root, "Runs") if x.startswith("- 24 deg NV control")]
        self.assertEqual(len(told), 1)
        self.assertIn("500 t0 from rest; flow check over 300-500 t0", told[0])
        self.assertEqual([x for x in reproduction.runs_section(a, root, "Runs", nv_checks=False)
                          if x.startswith("- 24 deg NV control")], [])


if __name__ == "__main__":
    unittest.main()
