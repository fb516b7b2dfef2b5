"""vibrochute.stage_report.not_finished and stage_summary: a stage with no results says
whether it never ran or how far it got, in t0 from its newest restart (flow stages step
at dt_max, a vibrate stage at the phase-locked step), so that a report does not call a
case that ran for hours "not run"; finished means done, stamped by make and holding
nothing beyond its final step, so that a case between or inside its CYCLES=auto chunks,
a case continued to more cycles, or a flow that gave up at FLOW_MAX is not called
finished (nor summarised as a finished run)."""
import json
import os
import tempfile
import unittest

from vibrochute.stage_report import not_finished, stage_summary


def stage(tmp, kind, params, restarts, status="running", final_step=None, stamp=None):
    meta = {"stage": kind, "status": status, "params": params}
    if final_step is not None:
        meta.update(final_step=final_step, dt=1e-4)
    with open(os.path.join(tmp, "meta.json"), "w") as f:
        json.dump(meta, f)
    os.makedirs(os.path.join(tmp, "restart"))
    for step in restarts:
        with open(os.path.join(tmp, "restart", f"state.{step}.restart"), "w") as f:
            f.write("x")
    if stamp:
        with open(os.path.join(tmp, stamp), "w") as f:
            f.write("stamped\n")


def verdict(tmp, name, steady):
    with open(os.path.join(tmp, name), "w") as f:
        json.dump({"steady": steady}, f)


class NotFinished(unittest.TestCase):
    def test_never_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(not_finished(os.path.join(tmp, "nothing")), "not run")

    def test_started_without_a_restart(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "flow", {"dt_max": "1e-4"}, [])
            self.assertEqual(not_finished(tmp), "started, no restart yet")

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
            stage(tmp, "flow", {"dt_max": "1e-4"}, [7500000], status="done", final_step=7500000, stamp="done")
            self.assertEqual(not_finished(tmp), "finished, not post-processed")
            self.assertEqual(stage_summary(tmp)["ran_t0"], 750)

    def test_a_flow_that_gave_up_at_flow_max_is_not_finished(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "flow", {"dt_max": "1e-4"}, [3000000], status="done", final_step=3000000)
            verdict(tmp, "flow-check.json", False)
            self.assertEqual(not_finished(tmp), "not steady yet at 300 t0")
            self.assertIsNone(stage_summary(tmp))

    def test_a_cycles_auto_case_between_chunks_is_not_steady_yet(self):
        with tempfile.TemporaryDirectory() as tmp:
            # a chunk finished (status done) and its steady test said no; the next chunk
            # runs; a stamp of an earlier fixed CYCLES stays
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "0.2", "nphase": "8"}, [4300000, 4400000],
                  status="done", final_step=4300000, stamp="done.c3")
            verdict(tmp, "steady.json", False)
            with open(os.path.join(tmp, "bulk_series.csv"), "w") as f:
                f.write("step\n")
            self.assertEqual(not_finished(tmp), "not steady yet at 440 t0")
            self.assertIsNone(stage_summary(tmp))
            verdict(tmp, "steady.json", True)  # steady: sampling until SAMPLE_TIME
            self.assertEqual(not_finished(tmp), "sampling at 440 t0")

    def test_a_case_stopped_at_max_time_says_so_while_it_holds_that_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "0.2", "nphase": "8"}, [4300000, 5000000],
                  status="done", final_step=5000000)
            verdict(tmp, "steady.json", False)
            with open(os.path.join(tmp, "bulk_series.csv"), "w") as f:
                f.write("step\n")
            record = {"max_time": 500.0, "sample_time": 200.0, "ran_t0": 500.0, "final_step": 5000000,
                      "steady": False, "sampled_t0": 0.0}
            with open(os.path.join(tmp, "stopped.json"), "w") as f:
                json.dump(record, f)
            self.assertEqual(not_finished(tmp), "stopped at MAX_TIME 500 t0: not steady after 500 t0")
            self.assertIsNone(stage_summary(tmp))
            # a record without what auto_cycles writes is an error that names it
            with open(os.path.join(tmp, "stopped.json"), "w") as f:
                json.dump({"final_step": 5000000, "max_time": "500"}, f)
            with self.assertRaisesRegex(ValueError, r"stopped.json: expected max_time, ran_t0, sample_time, "
                                                    r"sampled_t0, steady \(numbers; steady true or false\)"):
                not_finished(tmp)
            with open(os.path.join(tmp, "stopped.json"), "w") as f:
                json.dump(record, f)
            # run again (a larger MAX_TIME): running, before its first restart
            with open(os.path.join(tmp, "meta.json")) as f:
                meta = json.load(f)
            with open(os.path.join(tmp, "meta.json"), "w") as f:
                json.dump(dict(meta, status="running"), f)
            self.assertEqual(not_finished(tmp), "not steady yet at 500 t0")
            with open(os.path.join(tmp, "meta.json"), "w") as f:
                json.dump(meta, f)
            # continued with a larger MAX_TIME: its newest restart is beyond that run
            with open(os.path.join(tmp, "restart", "state.5100000.restart"), "w") as f:
                f.write("x")
            self.assertEqual(not_finished(tmp), "not steady yet at 510 t0")
            # ... or the record is of another run than the one meta.json holds
            os.remove(os.path.join(tmp, "restart", "state.5100000.restart"))
            record["final_step"] = 4300000
            with open(os.path.join(tmp, "stopped.json"), "w") as f:
                json.dump(record, f)
            self.assertEqual(not_finished(tmp), "not steady yet at 500 t0")

    def test_a_case_continued_to_more_cycles_is_not_finished(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "0.2", "nphase": "8"}, [500000, 600000],
                  status="done", final_step=500000, stamp="done.c10")
            self.assertEqual(not_finished(tmp), "unfinished at 60 t0")
            self.assertIsNone(stage_summary(tmp))

    def test_a_record_it_cannot_read_says_so_without_a_number(self):
        with tempfile.TemporaryDirectory() as tmp:
            stage(tmp, "vibrate", {"dt_max": "1e-4", "freq": "x", "nphase": "8"}, [1000])
            self.assertEqual(not_finished(tmp), "unfinished")


if __name__ == "__main__":
    unittest.main()
