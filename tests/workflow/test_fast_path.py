"""vibrochute/fast_path.py on stubbed comparisons: per case the fastest preset the rule
allows and no measurement contradicts, else the reference; a preset that differs gives
way to the next even when that one has not run (planned); the plan then moves cases,
together where only that saves, to the combination of least core time in all, compared
only where the stages of unknown cost are the same; the cost counts every stage the
chosen cases need, each once (base and bed of every tree used, NV controls)."""
import argparse
import json
import os
import tempfile
import unittest
from unittest import mock

from vibrochute import fast_path
from vibrochute.thermo import LoopTotals

BED = {"surface": 45.0, "meta": {"base_top": 4.0, "derived": {"kn": 2e5, "diameter": 1.0, "particle_mass": 1.0}}}


def stage(kn, u_surface, wall_h=1.0):
    """A stage's measures: a bed like BED with contacts kn, its velocities and BVF."""
    meta = {"base_top": 4.0, "derived": dict(BED["meta"]["derived"], kn=kn)}
    return {"surface": 45.0, "meta": meta, "u_surface": (u_surface, 0.01), "u_mean": (u_surface / 2, 0.01),
            "bvf": (0.57, 1e-4), "wall_s": wall_h * 3600, "atom_steps": 1e9}


# preset -> (theta, f) -> measures; reference everywhere; at 24 degrees fast 10 % off at
# NV (and on at f = 0.2, which starts from that NV flow); at 20 degrees fast on at NV and
# at f = 0.2
RUNS = {"reference": {("24", "0"): stage(2e5, 19.0), ("24", "0.2"): stage(2e5, 21.0), ("24", "1"): stage(2e5, 19.2),
                      ("20", "0"): stage(2e5, 10.0), ("20", "0.2"): stage(2e5, 11.0)},
        "fast": {("24", "0"): stage(2e4, 20.9), ("24", "0.2"): stage(2e4, 21.1),
                 ("20", "0"): stage(2e4, 10.1), ("20", "0.2"): stage(2e4, 11.1)},
        "balanced": {}}


def measures(a, preset, theta, freq, scatter=None):
    return RUNS[preset].get((theta, freq))


def summary(d):
    # every stage folder of the stubbed runs has finished, one hour each, a balanced one
    # 0.1 h (so that its plan is the cheapest: fast_path.plan keeps it)
    hours = 0.1 if "-balanced" in d else 1.0
    return {"wall_s": 3600.0 * hours, "core_s": 3600.0 * hours, "atom_steps": 1e9, "meta": {}, "ran_t0": 200.0,
            "steady": "steady from 0 t0"}


def totals(d):
    # ... on one rank
    return LoopTotals(3600.0, 1e9, 1e6, 3600.0)


class FastPath(unittest.TestCase):
    def setUp(self):
        self.a = argparse.Namespace(runs="/runs", scene="paper", mode="particles", presets="fast balanced",
                                    gamma="0.5", nphase="8", cases="24:0 24:0.2 24:1", cores=2)
        patches = [mock.patch.object(fast_path, "measures", measures),
                   mock.patch.object(fast_path, "stage_summary", summary),
                   mock.patch.object(fast_path, "loop_totals", totals)]
        for p in patches:
            p.start()
            self.addCleanup(p.stop)

    def test_choices(self):
        picks = {case: fast_path.choice(self.a, *case.split(":"), None)[:2] for case in self.a.cases.split()}
        # f = 0.2: fast valid (t_sound / T = 0.064) and within 3 % of the reference, but
        # started from its NV flow, 10 % off: balanced (not run yet) instead
        self.assertEqual(picks["24:0.2"][0], "balanced")
        self.assertIn("fast: its NV control differs from the reference's", picks["24:0.2"][1])
        # where the NV flow agrees too, fast it is
        preset, why, _, _ = fast_path.choice(self.a, "20", "0.2", None)
        self.assertEqual(preset, "fast")
        self.assertIn("fast: valid by the rule, agrees with the reference", why)
        # f = 1: 45 / sqrt(2e4) = 0.32 > 0.1 for both softened presets: the reference
        self.assertEqual(picks["24:1"][0], "reference")
        self.assertIn("fast: t_sound / T = 0.32 > 0.1", picks["24:1"][1])
        # NV: fast 10 % off gives way to balanced, not run yet
        self.assertEqual(picks["24:0"][0], "balanced")
        self.assertIn("fast: differs from the reference (u_surface, u_mean)", picks["24:0"][1])

    def test_a_preset_whose_case_stopped_unsteady_gives_way(self):
        # balanced's 24:0.2 ran to its MAX_TIME without a steady sample: not shown to agree
        record = {"max_time": 2000.0, "sample_time": 200.0, "ran_t0": 2000.0, "final_step": 1,
                  "steady": False, "sampled_t0": 0.0}
        stops = {("balanced", "24", "0.2"): record}
        with mock.patch.object(fast_path, "given_up", lambda a, p, t, f: stops.get((p, t, f))):
            preset, why, _, _ = fast_path.choice(self.a, "24", "0.2", None)
        self.assertEqual(preset, "reference")
        self.assertIn("balanced: stopped at MAX_TIME 2000 t0: not steady after 2000 t0", why)

    def test_a_stopped_case_is_found_in_its_own_folder(self):
        # given_up reads the preset's case folder (not its NV control's, nor another preset's)
        record = {"max_time": 2000.0, "sample_time": 200.0, "ran_t0": 2000.0, "final_step": 100,
                  "steady": False, "sampled_t0": 0.0}
        with tempfile.TemporaryDirectory() as tmp:
            a = argparse.Namespace(**dict(vars(self.a), runs=tmp))
            d = os.path.join(tmp, "paper-particles-balanced", "theta24", "f0.2-G0.5-n8", "vibrate")
            os.makedirs(d)
            for name, data in (("meta.json", {"stage": "vibrate", "status": "done", "final_step": 100}),
                               ("stopped.json", record)):
                with open(os.path.join(d, name), "w") as f:
                    json.dump(data, f)
            self.assertEqual(fast_path.given_up(a, "balanced", "24", "0.2"), record)
            for other in (("balanced", "24", "0"), ("fast", "24", "0.2"), ("balanced", "24", "1")):
                self.assertIsNone(fast_path.given_up(a, *other))
            # the case's row says so, not "not finished yet"
            self.assertEqual(fast_path.versus("balanced", None, None, d),
                             "stopped at MAX_TIME 2000 t0: not steady after 2000 t0")

    def test_the_plan_moves_cases_together_where_that_costs_less(self):
        # 19 degrees, stiff (the study's contacts: valid at every f) agrees at NV and f = 0.2
        # and differs at f = 1, which takes the reference and with it the reference's base,
        # bed and NV control: taking the reference at NV and f = 0.2 too drops stiff's
        # base, bed, NV and case, 4 h for 1 h more. Neither move alone saves anything (the
        # other case keeps stiff's NV control): only the two together find it.
        runs = {"reference": {("19", f): stage(2e5, 1.0) for f in ("0", "0.2", "1")},
                "stiff": {("19", "0"): stage(2e5, 1.0), ("19", "0.2"): stage(2e5, 1.0), ("19", "1"): stage(2e5, 1.5)}}
        a = argparse.Namespace(**dict(vars(self.a), presets="stiff", cases="19:0 19:0.2 19:1"))
        equal = {"wall_s": 3600.0, "core_s": 3600.0, "atom_steps": 1e9, "meta": {}, "ran_t0": 200.0, "steady": ""}
        with mock.patch.object(fast_path, "measures", lambda a, p, t, f, s=None: runs[p].get((t, f))), \
                mock.patch.object(fast_path, "stage_summary", lambda d: equal):
            self.assertEqual(fast_path.choice(a, "19", "0.2", None)[0], "stiff")
            picks, note = fast_path.plan(a, None)
            self.assertEqual(note, "")
            self.assertEqual({c: p[0] for c, p in picks.items()}, {"19:0": "reference", "19:0.2": "reference", "19:1": "reference"})
            for case in ("19:0", "19:0.2"):
                self.assertIn("reference taken instead of stiff: with the moves at 19:0, 19:0.2 together the path's "
                              "stages cost 3 h less core time in all", picks[case][1])
            # a stage of unknown cost (not finished, or no logs) that the cheaper plan drops:
            # the plans cannot be compared, the choices stand
            unfinished = lambda d: None if d.endswith("paper-particles-stiff/theta19/flow") else equal  # noqa: E731
            with mock.patch.object(fast_path, "stage_summary", unfinished):
                picks, note = fast_path.plan(a, None)
            self.assertEqual(picks["19:0.2"][0], "stiff")
            self.assertEqual(note, "decided among the plans that share the choices' 1 stage(s) of unknown cost "
                                   "(not finished, or without logs)")
            # one that every plan needs (the reference's base) cancels: the move stands
            no_logs = lambda d: dict(equal, wall_s=0.0, core_s=0.0) if d.endswith("paper-particles/base") else equal  # noqa: E731
            with mock.patch.object(fast_path, "stage_summary", no_logs):
                picks, _ = fast_path.plan(a, None)
            self.assertEqual(picks["19:0.2"][0], "reference")
            # too many combinations to cost: the choices stand, and the note says so
            with mock.patch.object(fast_path, "MAX_PLANS", 2):
                picks, note = fast_path.plan(a, None)
            self.assertEqual(picks["19:0.2"][0], "stiff")
            self.assertEqual(note, "not optimised: more than 2 combinations of the allowed presets")

    def test_cost_counts_every_needed_stage_once(self):
        text = "\n".join(fast_path.lines(self.a, None))
        # reference: base, bed, NV, f = 1; balanced: base, bed, NV, f = 0.2 (its stages
        # stubbed as finished, its measures not yet there)
        self.assertIn("8 of 8 finished, 4.4 h of LIGGGHTS loop time", text)
        self.assertIn("| 24 deg, NV | balanced |", text)
        self.assertIn("not run yet (planned)", text)
        self.assertIn("| 24 deg, f = 0.2 | balanced |", text)
        self.assertIn("| 24 deg, f = 1 | reference |", text)
        self.assertIn("is the reference", text)

    def test_target_bounds_by_the_longest_chain_and_by_core_time(self):
        def c(spent, missing=(), unknown=()):
            return {"spent": spent, "missing": list(missing), "unknown": list(unknown)}
        h = 3600.0
        chains = [["base", "bed", "nv", "f1"], ["base", "bed", "nv", "f10"]]
        # one rank each: the chain base + bed + nv + f1 = 3.5 h alone passes 3 h
        spent = {"base": (0.1 * h, 0.1 * h), "bed": (0.4 * h, 0.4 * h), "nv": (2 * h, 2 * h),
                 "f1": (1 * h, 1 * h), "f10": (0.5 * h, 0.5 * h)}
        self.assertIn("at least 3.5 h of wall time: NOT met", fast_path.target_line(chains, c(spent, ["f10"]), 2))
        self.assertIn("(loop time x ranks; every stage on 1 rank)", fast_path.target_line(chains, c(spent), 2))
        # shorter chains (2.1 h), but 6.4 h of core time (runs on several ranks) over 2 cores
        spent = {k: (v[0] * 0.6, v[1] * 1.6) for k, v in spent.items()}
        line = fast_path.target_line(chains, c(spent), 2)
        self.assertIn("(loop time x ranks)", line)  # 1.6 / 0.6 = 2.67: runs on different counts, no one number
        self.assertIn("every stage on 3 ranks", fast_path.target_line(
            chains, c({k: (v[0], 3 * v[0]) for k, v in spent.items()}), 2))
        mixed = dict(spent, base=(0.1 * h, 0.1 * h))
        self.assertIn("(loop time x ranks)", fast_path.target_line(chains, c(mixed), 2))
        self.assertIn("at least 3.2 h", line)
        self.assertIn("NOT met", line)
        # within both bounds: undecided while a stage runs or a cost is unknown, never "met"
        small = {k: (v[0] / 4, v[1] / 4) for k, v in spent.items()}
        self.assertIn("not decided yet (1 stages to run or finish)", fast_path.target_line(chains, c(small, ["f10"]), 2))
        self.assertIn("their cost is unknown", fast_path.target_line(chains, c(small, unknown=["base"]), 2))
        self.assertIn("not excluded by these bounds", fast_path.target_line(chains, c(small), 2))
        self.assertNotIn(": met", fast_path.target_line(chains, c(small), 2))

    def test_a_case_not_finished_is_told_from_one_not_run(self):
        import os
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(fast_path.versus("fast", None, None, d), "not run yet (planned)")
            open(os.path.join(d, "meta.json"), "w").close()
            self.assertEqual(fast_path.versus("fast", None, None, d), "not finished yet")

    def test_where_the_time_goes(self):
        # the three stages of most core time, largest first, with how long each ran
        h = 3600.0
        c = {"spent": {"/runs/a/base": (0.1 * h, 0.1 * h), "/runs/a/nv": (2 * h, 2 * h),
                       "/runs/a/f1": (1 * h, 1 * h), "/runs/a/f10": (0.5 * h, 4 * h)}}
        line = fast_path.largest_stages(c, "/runs")
        self.assertEqual(line, "Most of that core time: `a/f10` 4 h (200 t0 run, steady from 0 t0); "
                               "`a/nv` 2 h (200 t0 run, steady from 0 t0); `a/f1` 1 h (200 t0 run, steady from 0 t0).")

    def test_a_missing_reference_bed_leaves_the_case_to_the_reference(self):
        with mock.patch.dict(RUNS, {"reference": {}}):
            preset, why, _, _ = fast_path.choice(self.a, "24", "0.2", None)
        self.assertEqual(preset, "reference")
        self.assertIn("fast: the rule needs a reference stage of 24 deg", why)


if __name__ == "__main__":
    unittest.main()
