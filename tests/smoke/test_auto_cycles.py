"""CYCLES=auto: the vibrate stage runs in chunks of CHUNK_TIME t0 until chutepost steady
finds a steady window of at least MIN_TIME t0, samples SAMPLE_TIME t0 after it, and the
profiles average only those; without a steady state within MAX_TIME it stops and says
so. Durations are times: the same settings give the same times at any frequency."""
import json
import os
import subprocess
import unittest

import smokelib as S
from vibrochute.stage_report import not_finished

ARGS = ["SCENE=smoke", f"RUNS={S.RUNS}", "NP=1", "CYCLES=auto", "CHUNK_TIME=1",
        "VARS=atom_format=text atom_ext=txt"]


def make(*extra):
    return subprocess.run(["make", "-C", S.REPO, "--no-print-directory", "run", *ARGS, *extra],
                          capture_output=True, text=True)


class AutoCycles(unittest.TestCase):
    def test_static_bed_is_steady_and_sampled(self):
        # A bed far below its angle of repose, barely shaken: at rest but for a residual
        # kinetic energy of 1e-7 that still relaxes by 5.6 % over a 3 t0 window (measured; a significant but
        # negligible drift, accepted by --rel-tol). At 19 degrees and Gamma 0.5 the smoke
        # bed creeps and dilates for more than 20 t0 (measured) and is rightly not steady.
        res = make("THETA=10", "FREQ=10", "GAMMA=0.05", "SAMPLE_TIME=1", "MAX_TIME=6",
                   "BLOCK_TIME=0.2", "MIN_TIME=1", "STEADY_ARGS=--rel-tol 0.1")
        self.assertEqual(res.returncode, 0, res.stderr[-2000:])
        d = os.path.join(S.scene_dir(), "theta10", "f10-G0.05-n8", "vibrate")
        with open(os.path.join(d, "steady.json")) as fh:
            steady = json.load(fh)
        self.assertTrue(steady["steady"])
        # a window of at least MIN_TIME (1 t0 = 5 blocks of 0.2 t0) and of the default 10 blocks
        self.assertEqual(steady["criteria"]["min_window"], 10)
        self.assertGreaterEqual(steady["units_total"] - steady["from_index"], 5)
        vib = S.load_meta(d)["vibration"]
        self.assertGreaterEqual(S.load_meta(d)["final_step"] * vib["dt"] - steady["from_first_time"],
                                1 - 1e-9)
        with open(os.path.join(d, "profiles.json")) as fh:
            prof = json.load(fh)
        self.assertGreaterEqual(prof["first_step"] * vib["dt"] + 1e-9, steady["from_first_time"])
        self.assertEqual(prof["frames_skipped_before_from"] > 0, steady["from_index"] > 0)
        # the same series is never steady when the window must be longer than the run
        ran = S.load_meta(d)["final_step"] * vib["dt"]
        res = subprocess.run([S.CHUTEPOST, "steady", "--run", d, "-o", os.path.join(d, "short.csv"),
                              "--block-time", "0.2", "--min-time", str(2 * ran), "--rel-tol", "0.1"],
                             capture_output=True, text=True)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(d, "short.json")) as fh:
            short = json.load(fh)
        self.assertFalse(short["steady"])
        # a minimum time longer than 10 blocks sets the window: 2 ran / 0.2 t0 blocks
        self.assertLessEqual(abs(short["criteria"]["min_window"] - 2 * ran / 0.2), 1)

    def test_gives_up_after_max_cycles_and_says_so(self):
        res = make("THETA=19", "FREQ=1", "SAMPLE_TIME=1000", "MAX_TIME=20")
        self.assertNotEqual(res.returncode, 0)
        self.assertIn("within --max-time 20 t0; stopping", res.stderr)
        # recorded, so that a report tells a case stopped for good from one between chunks
        d = os.path.join(S.scene_dir(), "theta19", "f1-G0.5-n8", "vibrate")
        with open(os.path.join(d, "stopped.json")) as fh:
            record = json.load(fh)
        self.assertEqual((record["max_time"], record["sample_time"]), (20, 1000))
        self.assertEqual(record["final_step"], S.load_meta(d)["final_step"])
        self.assertGreaterEqual(record["ran_t0"], 20)
        self.assertRegex(not_finished(d), r"^stopped at MAX_TIME 20 t0: (not steady|steady, [0-9.]+ of 1000 t0 sampled) "
                                          r"after 2\d t0$")
        # run on with a larger MAX_TIME: it goes on from that run and its record follows
        res = make("THETA=19", "FREQ=1", "SAMPLE_TIME=1000", "MAX_TIME=22")
        self.assertNotEqual(res.returncode, 0)
        with open(os.path.join(d, "stopped.json")) as fh:
            record = json.load(fh)
        self.assertEqual(record["max_time"], 22)
        self.assertEqual(record["final_step"], S.load_meta(d)["final_step"])
        self.assertGreaterEqual(record["ran_t0"], 22)



if __name__ == "__main__":
    unittest.main()
