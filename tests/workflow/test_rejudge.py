"""workflow/rejudge_steady.py (vibrochute.rejudge): a finished CYCLES=auto case whose dumps
are gone is judged again by the steady test in force on the bulk series it keeps, with
chutepost itself (VC_CHUTEPOST): its earlier verdict kept beside, the series untouched,
a second run a no-op; a case make can still judge, or one without its series, refused
by name. The run table then shows the share of the sample before the new steady start."""
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest

from vibrochute.rejudge import CannotRejudge, rejudge
from vibrochute.stage_report import early_sample, stage_summary

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CHUTEPOST = os.environ.get("VC_CHUTEPOST", os.path.join(REPO, "build", "postproc", "chutepost"))
AMPLITUDE = 0.316628698882306  # Gamma 0.5 at f = 0.2 (SPEC.md 5)


def finished_case(d, theta="24", drift_until=300.0, ran=600.0, sampled_from=100.0):
    """A paper-scene f = 0.2 case as a packed one arrives: meta.json, done.cauto,
    dumps/PRUNED.txt, its bulk series (the velocities fall by 20 % to 1 until drift_until
    t0, then stay, 1 % noise), profiles averaged from sampled_from t0 and a verdict of the
    earlier test, steady from there, with its steady.csv."""
    os.makedirs(os.path.join(d, "dumps"))
    steps = round(ran / 1e-4)
    meta = {"stage": "vibrate", "status": "done", "scene": "paper", "accuracy": "reference", "dt": 1e-4,
            "final_step": steps, "theta": float(theta), "mode": "particles", "base_top": 4.0, "flow_type": 2,
            "base_type": 1, "box": {"Lx": 20.0, "Ly": 10.0, "zlo": -3.0}, "density": 6 / 3.141592653589793,
            "params": {"theta": theta, "freq": "0.2", "Gamma": "0.5", "nphase": "8", "vib_from": "nv"},
            "vibration": {"Gamma": 0.5, "amplitude": AMPLITUDE, "cycles": round(ran * 0.2), "dt": 1e-4,
                          "dump_cycles": 1, "freq": 0.2, "nphase": 8, "period_steps": 50000,
                          "phase_steps": 6250, "start_step": 0}}
    files = {"meta.json": json.dumps(meta), "done.cauto": "120\n", "dumps/PRUNED.txt": "pruned\n",
             "profiles.json": json.dumps({"first_step": round(sampled_from / 1e-4), "last_step": steps}),
             "steady.csv": "cycle,time,u_surface,u_mean,bvf,ke\n0,0,1,1,0.6,0.1\n",
             "steady.json": json.dumps({"steady": True, "from_first_time": sampled_from, "from_index": 0,
                                        "criteria": {"rel_tol": 0.005},
                                        "tests": {"u_surface": {"relative_drift": 0.003, "t": 1.0,
                                                                "slope": -1e-4, "steady": True}}})}
    for name, text in files.items():
        with open(os.path.join(d, name), "w") as fh:
            fh.write(text)
    rng = random.Random(1)
    with open(os.path.join(d, "bulk_series.csv"), "w") as fh:
        fh.write(f"# chutepost steady bulk series; settings: bulk=1 dt={1e-4:.17g} freq={0.2:.17g} nphase=8 "
                 f"base_top=4 amplitude={AMPLITUDE:.17g} base_motion=1 flow_types=2\n")
        fh.write("step,time,u_surface,u_mean,bvf,ke\n")
        for step in range(0, steps + 1, 6250):
            t = step * 1e-4
            trend = 1.0 + 0.2 * max(0.0, (drift_until - t) / drift_until)
            noisy = [x * trend * (1 + s * rng.gauss(0, 1)) for x, s in ((20, 0.01), (12, 0.01), (80, 0.02))]
            fh.write(f"{step},{t:g},{noisy[0]},{noisy[1]},{0.56 * (1 + 0.001 * rng.gauss(0, 1))},{noisy[2]}\n")


@unittest.skipUnless(os.access(CHUTEPOST, os.X_OK), "chutepost not built")
class Rejudge(unittest.TestCase):
    def setUp(self):
        self.d = tempfile.mkdtemp(prefix="vc-rejudge-")
        self.addCleanup(shutil.rmtree, self.d, True)
        finished_case(self.d)

    def read(self, name, d=None):
        with open(os.path.join(d or self.d, name)) as fh:
            return fh.read()

    def test_judged_again_by_the_test_in_force(self):
        series, before = self.read("bulk_series.csv"), json.loads(self.read("steady.json"))
        csv_before = self.read("steady.csv")
        earlier, now, changed = rejudge(self.d, CHUTEPOST)
        self.assertTrue(changed)
        self.assertEqual(earlier, before)
        self.assertEqual(json.loads(self.read("steady-earlier.json")), before)
        self.assertEqual(self.read("steady-earlier.csv"), csv_before)
        self.assertEqual(json.loads(self.read("steady.json")), now)
        self.assertTrue(now["steady"])
        # the 20 % fall ends at 300 t0: the test in force starts the window near it, not at 100
        self.assertGreaterEqual(now["from_first_time"], 200.0)
        self.assertLessEqual(now["from_first_time"], 320.0)
        self.assertTrue(all("se_inflation" in t for t in now["tests"].values()))
        self.assertEqual(now["criteria"]["rel_tol"], 0.005)  # 24 degrees' tolerance
        self.assertEqual(self.read("bulk_series.csv"), series)  # chutepost ran on a copy
        self.assertEqual(sorted(n for n in os.listdir(self.d) if n.startswith("rejudge-")), [])
        # the run table: the profiles still average from 100 t0, before the new start
        start = now["from_first_time"]
        row = stage_summary(self.d)["steady"]
        self.assertIn(f"steady from {start:.4g} t0, sampled 100-600 t0 (averaged from the earlier test's "
                      f"start, steady-earlier.json: {start - 100:.4g} of 500 t0 before the steady start)", row)
        self.assertNotIn("earlier test)", row)
        early = early_sample(self.d)
        self.assertEqual((early["first"], early["steady_from"]), (100.0, start))
        self.assertGreater(early["shift"], -0.2)  # the blocks from the start are slower, by less than the fall
        self.assertLess(early["shift"], 0.0)
        # again: nothing changes
        self.assertFalse(rejudge(self.d, CHUTEPOST)[2])
        # judged again after a change (here: a verdict edited to look older), the first
        # verdict stays the earlier one
        with open(os.path.join(self.d, "steady.json"), "w") as fh:
            json.dump(dict(now, from_first_time=0.0), fh)
        earlier, again, changed = rejudge(self.d, CHUTEPOST)
        self.assertTrue(changed)
        self.assertEqual((earlier, again), (before, now))

    def test_the_tolerance_is_the_angles(self):
        d = tempfile.mkdtemp(prefix="vc-rejudge-19-")
        self.addCleanup(shutil.rmtree, d, True)
        finished_case(d, theta="19")
        _, now, _ = rejudge(d, CHUTEPOST)
        self.assertEqual(now["criteria"]["rel_tol"], 0.1)  # steady_rel_tol@19 of the paper scene
        self.assertLess(now["from_first_time"], 200.0)  # a 20 % fall is steady sooner at 10 %

    def test_what_cannot_be_judged_again_is_refused_and_left_alone(self):
        before = os.listdir(self.d)
        os.remove(os.path.join(self.d, "done.cauto"))
        with self.assertRaisesRegex(CannotRejudge, "no done.cauto"):
            rejudge(self.d, CHUTEPOST)
        with open(os.path.join(self.d, "done.cauto"), "w") as fh:
            fh.write("120\n")
        os.remove(os.path.join(self.d, "dumps", "PRUNED.txt"))
        with self.assertRaisesRegex(CannotRejudge, "dumps are still here"):
            rejudge(self.d, CHUTEPOST)
        with open(os.path.join(self.d, "dumps", "PRUNED.txt"), "w") as fh:
            fh.write("pruned\n")
        verdict = json.loads(self.read("steady.json"))
        with open(os.path.join(self.d, "steady.json"), "w") as fh:
            json.dump(dict(verdict, block_time=10.0), fh)  # run with BLOCK_TIME=10
        with self.assertRaisesRegex(CannotRejudge, "block_time 10 t0, the scene's is 20"):
            rejudge(self.d, CHUTEPOST)
        with open(os.path.join(self.d, "steady.json"), "w") as fh:
            json.dump(verdict, fh)
        # a chutepost that fails leaves the stage as it was
        failing = os.path.join(self.d, "..", os.path.basename(self.d) + "-chutepost")
        with open(failing, "w") as fh:
            fh.write("#!/bin/sh\necho 'settings differ' >&2\nexit 2\n")
        os.chmod(failing, 0o755)
        self.addCleanup(os.remove, failing)
        with self.assertRaisesRegex(CannotRejudge, "chutepost steady failed: settings differ"):
            rejudge(self.d, failing)
        self.assertEqual(sorted(os.listdir(self.d)), sorted(before))
        self.assertEqual(json.loads(self.read("steady.json")), verdict)
        os.remove(os.path.join(self.d, "bulk_series.csv"))
        with self.assertRaisesRegex(CannotRejudge, "no bulk_series.csv"):
            rejudge(self.d, CHUTEPOST)

    def test_the_command_line_names_each_stage_and_fails_on_a_refusal(self):
        res = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "rejudge_steady.py"), self.d,
                              os.path.join(self.d, "nothing"), "--chutepost", CHUTEPOST],
                             capture_output=True, text=True)
        self.assertEqual(res.returncode, 1)
        self.assertRegex(res.stdout, rf"{self.d}: steady from \d+ t0 \(earlier steady from 100 t0\)")
        self.assertIn("nothing: not a vibrated stage", res.stderr)


if __name__ == "__main__":
    unittest.main()
