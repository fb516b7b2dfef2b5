"""vibrochute.stage_report.not_finished: a stage with no results says whether it never
ran or how far it got, in t0 from its newest restart (flow stages step at dt_max, a
vibrate stage at the phase-locked step), so that a report does not call a case that ran
for hours "not run", nor a finished one unfinished."""
import json
import os
import tempfile
import unittest

from vibrochute.stage_report import not_finished


def stage(tmp, kind, params, restarts, status="running"):
    with open(os.path.join(tmp, "meta.json"), "w") as f:
        json.dump({"stage": kind, "status": status, "params": params}, f)
    os.makedirs(os.path.join(tmp, "restart"))
    for step in restarts:
        with open(os.path.join(tmp, "restart", f"state.{step}.restart"), "w") as f:
            f.write("x")


class NotFinished(unittest.TestCase):
    def test_never_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(not_finished(os.path.join(tmp, "nothing")), "not run")

    def test_a_flow_counts_its_newest_restart_at_dt_max(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "flow", {"dt_max": "2.4e-4"}, [100000, 1700000, 300000])
            self.assertEqual(not_finished(tmp), "unfinished at 408 t0")

    def test_a_vibrated_case_counts_at_its_phase_locked_step(self):
        with tempfile.TemporaryDirectory() as tmp:
            # f = 0.3: period 3.333 t0, 8 bins of 4167 steps, dt = 1e-4 * 4166.67 / 4167
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "0.3", "nphase": "8"}, [333360])
            self.assertEqual(not_finished(tmp), "unfinished at 33.33 t0")

    def test_finished_without_results(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "flow", {"dt_max": "1e-4"}, [7500000], status="done")
            self.assertEqual(not_finished(tmp), "finished, not post-processed")

    def test_a_record_it_cannot_read_says_so_without_a_number(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "x", "nphase": "8"}, [1000])
            self.assertEqual(not_finished(tmp), "unfinished")

    def test_a_cycles_auto_case_between_chunks_is_not_steady_yet(self):
        with tempfile.TemporaryDirectory() as tmp:
            # a chunk finished (status done) and its steady test said no; the next chunk runs
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "0.2", "nphase": "8"}, [4300000, 4400000],
                  status="done")
            with open(os.path.join(tmp, "steady.json"), "w") as f:
                json.dump({"steady": False}, f)
            self.assertEqual(not_finished(tmp), "not steady yet at 440 t0")


if __name__ == "__main__":
    unittest.main()
