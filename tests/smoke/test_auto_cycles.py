"""CYCLES=auto: the vibrate stage runs in chunks until chutepost steady finds a steady
state, samples the requested cycles after it, and the profiles average only those;
without a steady state within MAX_CYCLES it stops and says so."""
import json
import os
import subprocess
import unittest

import smokelib as S

ARGS = ["SCENE=smoke", f"RUNS={S.RUNS}", "NP=1", "CYCLES=auto", "CHUNK_CYCLES=10",
        "VARS=atom_format=text atom_ext=txt"]


def make(*extra):
    return subprocess.run(["make", "-C", S.REPO, "--no-print-directory", "run", *ARGS, *extra],
                          capture_output=True, text=True)


class AutoCycles(unittest.TestCase):
    def test_static_bed_is_steady_and_sampled(self):
        res = make("THETA=19", "FREQ=10", "SAMPLE_CYCLES=10", "MAX_CYCLES=60")
        self.assertEqual(res.returncode, 0, res.stderr[-2000:])
        d = os.path.join(S.scene_dir(), "theta19", "f10-G0.5-n8", "vibrate")
        with open(os.path.join(d, "steady.json")) as fh:
            steady = json.load(fh)
        self.assertTrue(steady["steady"])
        self.assertGreaterEqual(steady["units_total"] - steady["from_index"], 10)
        with open(os.path.join(d, "profiles.json")) as fh:
            prof = json.load(fh)
        vib = S.load_meta(d)["vibration"]
        self.assertGreaterEqual(prof["first_step"] * vib["dt"] + 1e-9, steady["from_first_time"])
        self.assertEqual(prof["frames_skipped_before_from"] > 0, steady["from_index"] > 0)

    def test_gives_up_after_max_cycles_and_says_so(self):
        res = make("THETA=19", "FREQ=1", "SAMPLE_CYCLES=1000", "MAX_CYCLES=20")
        self.assertNotEqual(res.returncode, 0)
        self.assertIn("within --max 20 cycles; stopping", res.stderr)


if __name__ == "__main__":
    unittest.main()
