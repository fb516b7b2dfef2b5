"""workflow/auto_cycles.py (and vibrochute.steady_test): the count of the cycles a vibrate stage holds (after an
interrupted chunk the newest restart is beyond meta.json's final_step, the last chunk
that finished, and the count is that restart's); and the steady test it asks for (the
scene's times and drift tolerance, no share of the run as a minimum, an option of
--steady-args in place of the default: chutepost takes each option once)."""
import json
import os
import tempfile
import unittest

from auto_cycles import cycles_done, sampled_time
from vibrochute.steady_test import steady_command


def stage(tmp, final_step, restarts):
    os.makedirs(os.path.join(tmp, "restart"))
    with open(os.path.join(tmp, "meta.json"), "w") as f:
        json.dump({"final_step": final_step, "vibration": {"period_steps": 50000}}, f)
    with open(os.path.join(tmp, "final.restart"), "w") as f:
        f.write("state")
    for step in restarts:
        with open(os.path.join(tmp, "restart", f"state.{step}.restart"), "w") as f:
            f.write("state")


class CyclesDone(unittest.TestCase):
    def test_a_finished_chunk(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, 1300000, [1100000, 1200000, 1300000])
            self.assertEqual(cycles_done(tmp), 26)

    def test_an_interrupted_chunk_counts_to_its_newest_restart(self):
        # the case of the paper scene's f = 0.2 run: chunk of 26 cycles finished, the next
        # one stopped after its restart at step 1.7e6 (34 cycles)
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, 1300000, [1500000, 1600000, 1700000])
            self.assertEqual(cycles_done(tmp), 34)

    def test_a_cycle_begun_counts(self):
        # restart_every not a whole number of periods (the fast preset's time step): the
        # stage must be asked to finish the cycle its newest restart is in
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, 1300000, [1325000])
            self.assertEqual(cycles_done(tmp), 27)

    def test_a_new_stage_holds_none(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(cycles_done(tmp), 0)


class SampledTime(unittest.TestCase):
    def test_from_the_steady_start(self):
        steady = {"steady": True, "from_first_time": 300.0, "first_dumped_time": 0.0}
        self.assertEqual(sampled_time(steady, 500.0), 200.0)

    def test_only_what_is_still_dumped_counts(self):
        # restored at 400 t0 without its dumps: the profiles can start only there
        steady = {"steady": True, "from_first_time": 300.0, "first_dumped_time": 400.0}
        self.assertEqual(sampled_time(steady, 500.0), 100.0)

    def test_no_frame_dumped_since_the_resume_holds_no_sample(self):
        steady = {"steady": True, "from_first_time": 0.0, "first_dumped_time": None}
        self.assertEqual(sampled_time(steady, 500.0), 0.0)

    def test_not_steady_holds_no_sample(self):
        self.assertEqual(sampled_time({"steady": False, "from_first_time": 0.0}, 500.0), 0.0)


class SteadyCommand(unittest.TestCase):
    TIMES = {"block_time": 20.0, "min_time": 200.0, "rel_tol": 0.005}

    def command(self, steady_args):
        return steady_command("chutepost", "D", self.TIMES, steady_args)

    def test_the_scene_criterion(self):
        self.assertEqual(self.command(""), ["chutepost", "steady", "--run", "D", "--bulk-series",
                                            os.path.join("D", "bulk_series.csv"), "--block-time", "20.0",
                                            "--min-time", "200.0", "--min-fraction", "0", "--rel-tol", "0.005"])

    def test_steady_args_replace_a_default(self):
        cmd = self.command("--rel-tol 0.1 --t-max 3")
        self.assertEqual(cmd.count("--rel-tol"), 1)
        self.assertEqual(cmd[-4:], ["--rel-tol", "0.1", "--t-max", "3"])
        cmd = self.command("--min-fraction=0.5")
        self.assertEqual([x for x in cmd if x.startswith("--min-fraction")], ["--min-fraction=0.5"])


if __name__ == "__main__":
    unittest.main()
