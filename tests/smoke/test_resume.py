"""An interrupted vibrate stage, resumed by running the same command again, ends with
the same dumped steps (and phases) as an uninterrupted one; while it runs, its frames so
far can be post-processed from its meta.json."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import smokelib as S

FLOW = os.path.join(S.scene_dir(), "theta24", "flow")
ARGS = ["--upstream", FLOW, "--scene", "smoke", "--var", "theta=24", "--var", "freq=1",
        "--var", "cycles=6", "--var", "restart_every=5000", *S.TEXT_DUMPS]


def command(stage_dir):
    return S.STAGE + ["vibrate", "--dir", stage_dir, "--mpirun", S.SERIAL, *ARGS]


class Resume(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-resume-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_interrupted_run_resumes_to_same_dumps(self):
        ref = os.path.join(self.tmp, "ref")
        subprocess.run(command(ref), check=True, capture_output=True)

        cut = os.path.join(self.tmp, "cut")
        late = os.path.join(cut, "restart", "state.30000.restart")
        self.assertTrue(S.kill_when(command(cut), late), "the run ended before it could be interrupted")
        self.assertFalse(os.path.exists(os.path.join(cut, "final.restart")))
        self.assertLess(len(S.dump_steps(cut)), len(S.dump_steps(ref)))
        running = S.load_meta(cut)
        self.assertEqual((running["status"], running["final_step"]), ("running", None))
        cut_frames = self.frames_until(cut, 30000, running)  # written before the restart

        resumed = subprocess.run(command(cut), capture_output=True, text=True)
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        self.assertIn("resuming from", resumed.stderr)
        # the promise of the pruning: a finished stage keeps its two newest intermediate
        # restarts (while running, three; a snapshot at the kill races the pruning)
        self.assertLessEqual(len(os.listdir(os.path.join(cut, "restart"))), 2)
        self.assertEqual(S.dump_steps(cut), S.dump_steps(ref))
        self.assertEqual(S.dump_steps(cut, "contacts"), S.dump_steps(ref, "contacts"))
        vib_ref, vib_cut = S.load_meta(ref)["vibration"], S.load_meta(cut)["vibration"]
        # the deck checked the first step of the resumed run: the base moved on by exactly
        # the sine's increment from where the restart left it
        check = vib_cut.pop("base_check")
        self.assertGreater(check["step"], 1)
        self.assertLess(abs(check["error_d"]), 1e-9)
        vib_ref.pop("base_check")
        self.assertEqual(vib_ref, vib_cut)
        # the running stage's meta.json was the finished one's but for its status, end and
        # cost, and reads its frames so far exactly as the finished one reads them
        done = S.load_meta(cut)
        self.assertEqual(self.comparable(running), self.comparable(done))
        done_frames = self.frames_until(cut, 30000, done, name="done-frames")
        self.assertGreaterEqual(len(S.dump_steps(cut_frames)), 8)
        texts = []
        for frames in (cut_frames, done_frames):
            S.profiles(frames)
            with open(os.path.join(frames, "profiles.csv")) as fh:
                texts.append(fh.read())
        self.assertEqual(texts[0], texts[1])  # as text: empty bins hold nan
        # the base is where the formula says in every frame of the resumed run
        meta = S.load_meta(cut)
        z0 = S.base_z(cut, 0, meta)
        for step in S.dump_steps(cut):
            self.assertLess(abs(S.base_z(cut, step, meta) - z0 - S.expected_displacement(meta, step)), 1e-11)

    @staticmethod
    def comparable(meta):
        """meta.json without what only the end of a stage knows."""
        meta = json.loads(json.dumps(meta))
        for key in ("status", "final_step", "throughput"):
            meta.pop(key, None)
        meta["derived"].pop("final_step", None)
        meta["derived"].pop("base_check_step", None)
        meta["derived"].pop("base_check_error", None)
        meta["vibration"].pop("base_check", None)
        return meta

    def frames_until(self, stage_dir, last_step, meta, name="frames"):
        """A copy of the stage's frames up to last_step beside the given meta.json."""
        copy = os.path.join(self.tmp, f"{os.path.basename(stage_dir)}-{name}")
        os.makedirs(os.path.join(copy, "dumps"))
        for prefix in ("atoms", "contacts"):
            for step in S.dump_steps(stage_dir, prefix):
                if step <= last_step:
                    shutil.copy(S.dump_path(stage_dir, step, prefix), os.path.join(copy, "dumps"))
        with open(os.path.join(copy, "meta.json"), "w") as fh:
            json.dump(meta, fh)
        return copy

    def test_more_cycles_continue_a_finished_stage(self):
        d = os.path.join(self.tmp, "more")
        subprocess.run(command(d)[:-len(S.TEXT_DUMPS)] + S.TEXT_DUMPS, check=True, capture_output=True)
        longer = [a if a != "cycles=6" else "cycles=7" for a in command(d)]
        done = subprocess.run(longer, capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        vib = S.load_meta(d)["vibration"]
        self.assertEqual(S.dump_steps(d), [k * vib["phase_steps"] for k in range(8 * 7 + 1)])
        self.assertEqual(S.load_meta(d)["final_step"], 7 * vib["period_steps"])
        # fewer cycles than the stage holds: refused, nothing changed
        fewer = subprocess.run([a if a != "cycles=6" else "cycles=2" for a in command(d)],
                               capture_output=True, text=True)
        self.assertEqual(fewer.returncode, 2)
        self.assertIn("already holds 7 cycles", fewer.stderr)


if __name__ == "__main__":
    unittest.main()
