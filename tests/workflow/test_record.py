"""vibrochute/record.py: a running stage's meta.json (printed_record) is the finished
record's but for status and end; an interrupted continuation of a flow keeps, when it is
resumed, the final step of the final.restart it continues from."""
import unittest

from vibrochute.record import done_record, printed_record, running_record

PARAMS = {"theta": "24", "mode": "particles", "density": "1.909859317102744", "diameter": "1",
          "base_top": "4", "Lx": "20", "Ly": "10", "zlo": "-3", "flow_time": "600"}
PRINTED = {"dt": "0.0001", "flow_steps": "6000000", "sample_from": "4000000", "kn": "200000",
           "atom_columns": "id type x y z vx vy vz"}
RUN = {"stage": "flow", "scene": "paper", "accuracy": "reference", "launcher": "mpirun -np 1"}


class Record(unittest.TestCase):
    def test_running_record_is_the_finished_one_but_for_status_and_end(self):
        running = running_record("flow", PARAMS, {}, False)
        so_far = printed_record(RUN, PARAMS, PRINTED, None, None, running)
        done = done_record(RUN, PARAMS, dict(PRINTED, final_step="6000000"), None, None, [])
        self.assertEqual((so_far["status"], so_far["final_step"]), ("running", None))
        self.assertEqual(so_far["atom_columns"], ["id", "type", "x", "y", "z", "vx", "vy", "vz"])
        for meta in (so_far, done):
            meta.pop("status"), meta.pop("final_step"), meta["derived"].pop("final_step", None)
        self.assertEqual(so_far, done)

    def test_a_resumed_continuation_keeps_the_step_it_continues_from(self):
        finished = {"status": "done", "final_step": 5000000, "params": dict(PARAMS, flow_time="500")}
        first = running_record("flow", PARAMS, finished, True)
        self.assertEqual((first["final_step"], first["extended_from"]), (5000000, ["500"]))
        # interrupted: the next attempt finds that running record, same flow_time, and is
        # no extension to check_identity; final.restart is still the state to resume from
        resumed = running_record("flow", PARAMS, printed_record(RUN, PARAMS, PRINTED, None, None, first), False)
        self.assertEqual((resumed["final_step"], resumed["extended_from"]), (5000000, ["500"]))
        # a plain stage's running record has no final step
        self.assertNotIn("final_step", running_record("flow", PARAMS, running_record("flow", PARAMS, {}, False), False))


if __name__ == "__main__":
    unittest.main()
