"""Which restart workflow/pack_state.py packs, and which ones stage.py keeps while a stage
runs, when the stage has dumped frames already: a resume rewrites the frames from its
restart on and only those, so a packed state past the first frame loses frames unless
they travel with it. Fabricated stage directories (empty restart and dump files)."""
import json
import os
import shutil
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
from vibrochute import state_pack as pack_state
from vibrochute import stagedir as stage


class StageDir:
    def __init__(self, root, restarts, frames, status="running"):
        self.path = os.path.join(root, "flow")
        for sub in ("restart", "dumps"):
            os.makedirs(os.path.join(self.path, sub))
        with open(os.path.join(self.path, "meta.json"), "w") as fh:
            json.dump({"stage": "flow", "status": status}, fh)
        for step in restarts:
            self.touch("restart", f"state.{step}.restart", age=100)
        for step in frames:
            self.touch("dumps", f"atoms.{step}.txt")
            self.touch("dumps", f"contacts.{step}.txt")

    def touch(self, sub, name, age=0):
        path = os.path.join(self.path, sub, name)
        with open(path, "w") as fh:
            fh.write("x")  # own_restarts skips empty files (half-written)
        if age:
            t = os.path.getmtime(path) - age
            os.utime(path, (t, t))
        return path

    def restart_steps(self):
        return sorted(int(n.split(".")[1]) for n in os.listdir(os.path.join(self.path, "restart")))


class PackWindow(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-packwin-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def packed(self, st, with_dumps=False):
        restart, frames = pack_state.restart_and_frames(st.path, with_dumps)
        return os.path.basename(restart), sorted(os.path.basename(f) for f in frames)

    def test_before_the_window_the_newest_restart(self):
        st = StageDir(self.tmp, [100, 200, 300], [])
        self.assertEqual(self.packed(st), ("state.300.restart", []))

    def test_inside_the_window_the_restart_at_its_start(self):
        st = StageDir(self.tmp, [200, 300, 400, 500], [300, 350, 400, 450, 500])
        self.assertEqual(self.packed(st), ("state.300.restart", []))

    def test_restart_on_the_first_frame_is_whole_window(self):
        st = StageDir(self.tmp, [200, 300], [300])
        self.assertEqual(self.packed(st), ("state.300.restart", []))

    def test_with_dumps_the_newest_and_the_frames_before_it(self):
        st = StageDir(self.tmp, [300, 400, 500], [300, 400, 500])
        restart, frames = self.packed(st, with_dumps=True)
        self.assertEqual(restart, "state.500.restart")
        self.assertEqual(frames, ["atoms.300.txt", "atoms.400.txt", "contacts.300.txt",
                                  "contacts.400.txt"])

    def test_no_restart_before_the_frames_is_refused(self):
        st = StageDir(self.tmp, [400, 500], [300, 400])
        with self.assertRaises(SystemExit) as ctx:
            pack_state.restart_and_frames(st.path, False)
        self.assertIn("--with-dumps", str(ctx.exception))
        self.assertIn("step 300", str(ctx.exception))

    def test_a_finished_stage_packs_its_final_state(self):
        # not its newest periodic restart (an earlier step): the next stages start from
        # final.restart, which stage.py checks (a fast 19 degree flow packed without it
        # could not start its cases on the machine it went to)
        st = StageDir(self.tmp, [600, 700], [300, 400], status="done")
        with self.assertRaises(SystemExit) as ctx:
            pack_state.restart_and_frames(st.path, False)
        self.assertIn("final.restart: expected the finished stage's final state", str(ctx.exception))
        with open(os.path.join(st.path, "final.restart"), "w") as fh:
            fh.write("x")
        self.assertEqual(self.packed(st), ("final.restart", []))

    def test_a_restart_being_written_is_not_packed(self):
        st = StageDir(self.tmp, [100, 200], [])
        st.touch("restart", "state.300.restart")  # just written
        self.assertEqual(self.packed(st), ("state.200.restart", []))

    def test_running_prune_keeps_the_window_start(self):
        st = StageDir(self.tmp, range(100, 1001, 100), range(300, 1001, 50))
        stage.prune_restarts(st.path, keep=3, running=True)
        self.assertEqual(st.restart_steps(), [300, 800, 900, 1000])
        self.assertEqual(self.packed(st), ("state.300.restart", []))

    def test_running_prune_before_the_window_keeps_the_newest(self):
        st = StageDir(self.tmp, range(100, 1001, 100), [])
        stage.prune_restarts(st.path, keep=3, running=True)
        self.assertEqual(st.restart_steps(), [800, 900, 1000])

    def test_final_prune_keeps_the_newest_only(self):
        st = StageDir(self.tmp, range(100, 1001, 100), range(300, 1001, 50), status="done")
        stage.prune_restarts(st.path)
        self.assertEqual(st.restart_steps(), [900, 1000])


class Upstream(unittest.TestCase):
    """pack_state's upstream of a vibrated case: the NV flow, or the neighbouring case it
    started from (vib_from: a frequency, or a frequency and its phase bins), by the layout."""

    def test_the_nv_flow_or_the_neighbour(self):
        upstream_of = pack_state.upstream_of
        with tempfile.TemporaryDirectory() as tmp:
            dirs = {}
            for name, params in (("flow", {}), ("f0.2-G0.5-n8/vibrate", {"vib_from": "nv"}),
                                 ("f0.1-G0.5-n8/vibrate", {"vib_from": "0.2"}), ("f1-G0.5-n8/vibrate", {}),
                                 ("f0.1-G0.5-n40/vibrate", {"vib_from": "0.1-n8"}),
                                 ("f0.2-G0.5-n40/vibrate", {"vib_from": "0.1"})):
                d = dirs[name] = os.path.join(tmp, "theta24", name)
                os.makedirs(d)
                stage = "flow" if name == "flow" else "vibrate"
                with open(os.path.join(d, "meta.json"), "w") as f:
                    json.dump({"stage": stage, "params": params}, f)
            self.assertEqual(upstream_of(dirs["f0.2-G0.5-n8/vibrate"]), dirs["flow"])
            self.assertEqual(upstream_of(dirs["f1-G0.5-n8/vibrate"]), dirs["flow"])
            self.assertEqual(upstream_of(dirs["f0.1-G0.5-n8/vibrate"]), dirs["f0.2-G0.5-n8/vibrate"])
            # VIB_FROM=0.1-n8: the same frequency at 8 phase bins; 0.1: at the case's own 40
            self.assertEqual(upstream_of(dirs["f0.1-G0.5-n40/vibrate"]), dirs["f0.1-G0.5-n8/vibrate"])
            self.assertEqual(upstream_of(dirs["f0.2-G0.5-n40/vibrate"]), dirs["f0.1-G0.5-n40/vibrate"])


if __name__ == "__main__":
    unittest.main()
