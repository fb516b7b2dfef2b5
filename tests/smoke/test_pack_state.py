"""A flow stage killed mid-run, packed by workflow/pack_state.py and unpacked into an
empty RUNS directory (another machine), resumes there with the same make command:
the upstream stages are not run again and the dumps are those of an uninterrupted run,
also when it is killed inside its NV sample window (frames already dumped); a CYCLES=auto
case travels without its dumps, with the per-frame bulk series its steady test needs, and
samples its full SAMPLE_TIME from the frames it dumps after the resume."""
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import unittest

import smokelib as S

VARS = "VARS=atom_format=text atom_ext=txt flow_time=4 nv_sample_time=1 nv_dump_every=2000 restart_every=5000"


# sample window from step 30000 on; restarts every 1000 steps, so that the running stage
# prunes restarts inside the window
WINDOW_VARS = ("VARS=atom_format=text atom_ext=txt flow_time=6 nv_sample_time=3 "
               "nv_dump_every=2000 restart_every=1000")


def make_flow(runs, variables=VARS):
    return ["make", "-C", S.REPO, "--no-print-directory", f"RUNS={runs}", "SCENE=smoke", "NP=1",
            "THETAS=24", variables, "flow"]


def pack(flow, runs, state, *extra):
    subprocess.run([sys.executable, os.path.join(S.REPO, "workflow", "pack_state.py"), flow,
                    "--runs", runs, "-o", state, *extra], check=True)
    with tarfile.open(state) as tar:
        return set(tar.getnames())


# CYCLES=auto on the static 10 degree bed at f = 2 (blocks of one cycle); a tolerance that
# calls any window steady once it spans MIN_TIME, so that the chunks are known in advance:
# 1 t0 each, steady at 3 t0
AUTO = ["SCENE=smoke", "NP=1", "THETA=10", "FREQ=2", "CYCLES=auto", "CHUNK_TIME=1", "MIN_TIME=3",
        "SAMPLE_TIME=3", "BLOCK_TIME=0.5", "STEADY_ARGS=--rel-tol 1000 --min-window 4",
        "VARS=atom_format=text atom_ext=txt restart_every=1000"]


def make_case(runs):
    return ["make", "-C", S.REPO, "--no-print-directory", f"RUNS={runs}", *AUTO, "run"]


class PackState(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-pack-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def upstream_copy(self, runs):
        for stage in ("base", "bed"):
            shutil.copytree(os.path.join(S.scene_dir(), stage), os.path.join(runs, "smoke-particles", stage))
        return os.path.join(runs, "smoke-particles", "theta24", "flow")

    def test_killed_inside_the_sample_window(self):
        here = os.path.join(self.tmp, "here")
        flow = self.upstream_copy(here)
        self.assertTrue(S.kill_when(make_flow(here, WINDOW_VARS),
                                    os.path.join(flow, "restart", "state.34000.restart")))
        self.assertFalse(os.path.exists(os.path.join(flow, "done")))
        kept = sorted(int(n.split(".")[1]) for n in os.listdir(os.path.join(flow, "restart")))
        self.assertIn(30000, kept)  # the window start, kept by the running stage
        self.assertGreaterEqual(len([k for k in kept if k > 30000]), 3)
        self.assertIn(30000, S.dump_steps(flow))

        plain = pack(flow, here, os.path.join(self.tmp, "plain.tar.xz"))
        self.assertIn("smoke-particles/theta24/flow/restart/state.30000.restart", plain)
        self.assertFalse(any("/dumps/" in n for n in plain))
        full = pack(flow, here, os.path.join(self.tmp, "full.tar.xz"), "--with-dumps")
        newest = max(n for n in full if "/restart/state." in n)
        self.assertNotIn("state.30000.restart", newest)
        self.assertIn("smoke-particles/theta24/flow/dumps/atoms.30000.txt", full)

        for name in ("plain", "full"):
            there = os.path.join(self.tmp, name)
            with tarfile.open(os.path.join(self.tmp, f"{name}.tar.xz")) as tar:
                tar.extractall(there)
            res = subprocess.run(make_flow(there, WINDOW_VARS), capture_output=True, text=True)
            self.assertEqual(res.returncode, 0, res.stderr)
            moved = os.path.join(there, "smoke-particles", "theta24", "flow")
            self.assertEqual(S.dump_steps(moved), list(range(30000, 60001, 2000)), name)
            self.assertEqual(S.dump_steps(moved, "contacts"), list(range(30000, 60001, 2000)), name)

    def test_a_cycles_auto_case_travels_with_its_bulk_series(self):
        here = os.path.join(self.tmp, "here")
        self.upstream_copy(here)
        shutil.copytree(os.path.join(S.scene_dir(), "theta10", "flow"),
                        os.path.join(here, "smoke-particles", "theta10", "flow"),
                        ignore=shutil.ignore_patterns("restart"))
        flow = os.path.join("smoke-particles", "theta10", "flow")
        subprocess.run([sys.executable, os.path.join(S.REPO, "workflow", "flow_check.py"), os.path.join(here, flow),
                        "--chutepost", S.CHUTEPOST, "--no-fail"], check=True, capture_output=True)
        case = os.path.join(here, "smoke-particles", "theta10", "f2-G0.5-n8", "vibrate")
        # killed in its third chunk, after two steady tests wrote the series
        self.assertTrue(S.kill_when(make_case(here), os.path.join(case, "restart", "state.25000.restart")))
        self.assertTrue(os.path.exists(os.path.join(case, "bulk_series.csv")))
        names = pack(case, here, os.path.join(self.tmp, "case.tar.xz"))
        rel = "smoke-particles/theta10/f2-G0.5-n8/vibrate/"
        self.assertIn(rel + "bulk_series.csv", names)
        self.assertFalse(any("/dumps/atoms." in n or "/dumps/contacts." in n for n in names))
        # the NV control's results travel in place of its dumps, which make would need
        for name in ("profiles.csv", "profiles.json", "balance.csv", "flowcurve.csv", "dumps/PRUNED.txt", "log.lammps"):
            self.assertIn("smoke-particles/theta10/flow/" + name, names)
        restart = max(int(n.split(".")[-2]) for n in names if n.startswith(rel + "restart/state."))
        self.assertGreaterEqual(restart, 25000)
        with tarfile.open(os.path.join(self.tmp, "case.tar.xz")) as tar:
            series = tar.extractfile(rel + "bulk_series.csv").read().decode().splitlines()[2:]
        packed = [int(x.split(",")[0]) for x in series]
        self.assertEqual(packed[0], 0)
        self.assertGreater(max(packed), 20000)  # brought up to date by pack_state, not the 2 t0 check
        self.assertLessEqual(max(packed), restart)  # frames after it are dumped again
        self.assertTrue(set(s for s in S.dump_steps(case) if s <= restart) <= set(packed))

        there = os.path.join(self.tmp, "there")
        with tarfile.open(os.path.join(self.tmp, "case.tar.xz")) as tar:
            tar.extractall(there)
        res = subprocess.run(make_case(there), capture_output=True, text=True)
        self.assertEqual(res.returncode, 0, res.stderr)
        moved = os.path.join(there, rel)
        with open(os.path.join(moved, "steady.json")) as fh:
            steady = json.load(fh)
        dt = S.load_meta(moved)["dt"]
        end = S.load_meta(moved)["final_step"] * dt
        dumped = S.dump_steps(moved)
        # judged on the whole history: a frame every 1/16 t0 from step 0
        self.assertTrue(steady["steady"])
        self.assertEqual(steady["frames"], len(range(0, S.load_meta(moved)["final_step"] + 1, 625)))
        self.assertEqual(steady["from_first_time"], 0.0)
        # ... and sampled over SAMPLE_TIME of frames it dumped itself, not over the 3 t0
        # an uninterrupted run would have stopped at
        # the first frame from the restart on (at its step too when the restart is a
        # finished chunk's final state, whose frame the next chunk dumps again)
        first = min(dumped)
        self.assertTrue(restart <= first <= restart + 625, (restart, first))
        self.assertAlmostEqual(steady["first_dumped_time"], first * dt, places=9)
        self.assertGreaterEqual(end - first * dt, 3 - 1e-9)
        with open(os.path.join(moved, "profiles.json")) as fh:
            prof = json.load(fh)
        self.assertEqual(prof["first_step"], first)
        self.assertEqual(prof["frames_used"], len(dumped))

        # finished, it travels with its results in place of its dumps
        done = pack(moved, there, os.path.join(self.tmp, "done.tar.xz"))
        for name in ("profiles.csv", "network.csv", "steady.json", "done.cauto", "dumps/PRUNED.txt"):
            self.assertIn(rel + name, done)
        self.assertFalse(any("/dumps/atoms." in n for n in done))

        # once pruned, a finished case is not judged again when chutepost changes (with no
        # dumps left its steady test would count no sample and extend it)
        what_if = make_case(there)[:-1] + ["-n", "-W", "build/postproc/chutepost", "run"]  # as make names it
        self.assertIn("auto_cycles.py", subprocess.run(what_if, capture_output=True, text=True).stdout)
        subprocess.run([sys.executable, os.path.join(S.REPO, "workflow", "prune_dumps.py"), moved],
                       check=True, capture_output=True)
        self.assertNotIn("auto_cycles.py", subprocess.run(what_if, capture_output=True, text=True).stdout)
        res = subprocess.run([sys.executable, os.path.join(S.REPO, "workflow", "auto_cycles.py"),
                              "--dir", moved, "--chutepost", S.CHUTEPOST, "--scene", "smoke",
                              "--var", "theta=10", "--var", "freq=2"], capture_output=True, text=True)
        self.assertNotEqual(res.returncode, 0)
        self.assertIn("its dumps were pruned", res.stderr)
        # nor is its NV control, which travelled pruned, when flows run until steady, nor
        # its flow check (with no dumps there a check fails); the tree it came from, with
        # its dumps, is
        for runs, pruned in ((here, False), (there, True)):
            auto_flow = make_case(runs)[:-1] + ["-n", "-W", "build/postproc/chutepost", "FLOW_TIME=auto",
                                                "run", os.path.join(runs, flow, "flow-check.json")]
            res = subprocess.run(auto_flow, capture_output=True, text=True)
            self.assertEqual(res.returncode, 0, res.stderr)
            for script in ("auto_flow.py", "flow_check.py"):
                self.assertEqual(script not in res.stdout, pruned, (runs, script, res.stdout))
        res = subprocess.run([sys.executable, os.path.join(S.REPO, "workflow", "auto_flow.py"),
                              "--dir", os.path.join(there, flow),
                              "--chutepost", S.CHUTEPOST, "--scene", "smoke", "--var", "theta=10"],
                             capture_output=True, text=True)
        self.assertNotEqual(res.returncode, 0)
        self.assertIn("its dumps were pruned", res.stderr)

    def test_packed_state_resumes_elsewhere(self):
        here, there = os.path.join(self.tmp, "here"), os.path.join(self.tmp, "there")
        flow = self.upstream_copy(here)
        first = os.path.join(flow, "restart", "state.10000.restart")
        self.assertTrue(S.kill_when(make_flow(here), first), "the run ended before it could be interrupted")
        self.assertFalse(os.path.exists(os.path.join(flow, "done")))

        state = os.path.join(self.tmp, "state.tar.xz")
        names = pack(flow, here, state)
        with tarfile.open(state) as tar:
            tar.extractall(there)
        self.assertIn("smoke-particles/bed/final.restart", names)
        self.assertIn("smoke-particles/base/done", names)
        self.assertNotIn("smoke-particles/base/final.restart", names)  # not needed to resume
        self.assertFalse(any("/dumps/" in n for n in names))

        res = subprocess.run(make_flow(there), capture_output=True, text=True)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("resuming from", res.stderr)
        self.assertNotIn("stage.py base", res.stdout + res.stderr)
        self.assertNotIn("stage.py bed", res.stdout + res.stderr)
        moved = os.path.join(there, "smoke-particles", "theta24", "flow")
        self.assertEqual(S.dump_steps(moved), list(range(30000, 40001, 2000)))
        self.assertEqual(S.load_meta(moved)["final_step"], 40000)


if __name__ == "__main__":
    unittest.main()
