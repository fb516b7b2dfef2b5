"""workflow/prune_dumps.py on fabricated stage folders: a finished, post-processed stage
loses its dumps (and a superseded window's, dumps.before<step>/) and says so in
dumps/PRUNED.txt, its outputs kept; a stage whose network
is missing, or older than its dumps, or that is not finished, keeps them (exit 1)."""
import json
import os
import subprocess
import sys
import tempfile
import time
import unittest

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(REPO, "workflow", "prune_dumps.py")


def stage(root, name, status="done", outputs=("profiles.csv", "network.csv"), stale=()):
    d = os.path.join(root, name)
    os.makedirs(os.path.join(d, "dumps"))
    with open(os.path.join(d, "meta.json"), "w") as fh:
        json.dump({"stage": "vibrate", "status": status}, fh)
    for step in (100, 200):
        for kind, ext in (("atoms", "bin"), ("contacts", "txt")):
            with open(os.path.join(d, "dumps", f"{kind}.{step}.{ext}"), "w") as fh:
                fh.write("x" * 1000)
    later = time.time() + 10
    for name in outputs:
        path = os.path.join(d, name)
        with open(path, "w") as fh:
            fh.write("a,b\n1,2\n")
        t = later - 100 if name in stale else later
        os.utime(path, (t, t))
    return d


class PruneDumps(unittest.TestCase):
    def run_script(self, *dirs):
        return subprocess.run([sys.executable, SCRIPT, *dirs], capture_output=True, text=True)

    def test_post_processed_stage_is_pruned(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = stage(tmp, "case")
            os.makedirs(os.path.join(d, "dumps.before100"))
            res = self.run_script(d)
            self.assertEqual(res.returncode, 0, res.stderr)
            self.assertEqual(sorted(os.listdir(os.path.join(d, "dumps"))), ["PRUNED.txt"])
            with open(os.path.join(d, "dumps", "PRUNED.txt")) as fh:
                self.assertIn("2 frames (steps 100-200), 4 files, 4000 bytes deleted", fh.read())
            self.assertTrue(os.path.exists(os.path.join(d, "profiles.csv")))
            self.assertFalse(os.path.exists(os.path.join(d, "dumps.before100")))

    def test_stages_not_ready_keep_their_dumps(self):
        with tempfile.TemporaryDirectory() as tmp:
            cases = [stage(tmp, "no-network", outputs=("profiles.csv",)),
                     stage(tmp, "stale", stale=("network.csv",)),
                     stage(tmp, "running", status="running")]
            res = self.run_script(*cases)
            self.assertEqual(res.returncode, 1)
            for d in cases:
                self.assertEqual(len(os.listdir(os.path.join(d, "dumps"))), 4, d)
            self.assertIn("network.csv missing or older than the dumps", res.stderr)
            self.assertIn("not a finished stage", res.stderr)


if __name__ == "__main__":
    unittest.main()
