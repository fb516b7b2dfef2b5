"""Every make command shown in README.md and docs/*.md is one make knows: run as written
with -n (a dry run: nothing is built or simulated), it exits 0 and says nothing on
stderr, so a renamed target, a scene file that does not exist or a broken include fails
here. (What the commands do is tested by the smoke tests; the chutepost commands of the
documents run for real in tests/smoke/test_docs.py.)"""
import os
import shlex
import subprocess
import tempfile
import unittest

from documents import REPO, shell_blocks


def documented_make_commands():
    """(document, command) for every line of a fenced shell block that starts with make."""
    found = []
    for doc, block in shell_blocks():
        for line in block.replace("\\\n", " ").splitlines():
            command = line.split(" #")[0].strip()
            if command.startswith("make "):
                found.append((doc, command))
    return found


def dry_run(args, runs):
    # as a user types it: not inside the make that runs the tests (its MAKEFLAGS would
    # hand this make a jobserver it cannot use)
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    return subprocess.run(["make", "-n", "--no-print-directory", "-C", REPO, *args, f"RUNS={runs}"],
                          capture_output=True, text=True, env=env)


class DocumentedMake(unittest.TestCase):
    def test_the_documents_show_make_commands(self):
        commands = [c for _, c in documented_make_commands()]
        self.assertIn("make demo", commands)
        self.assertIn("make test", commands)
        self.assertGreater(len(commands), 10)

    def test_every_documented_make_command_is_known(self):
        with tempfile.TemporaryDirectory() as runs:
            for doc, command in documented_make_commands():
                with self.subTest(doc=doc, command=command):
                    res = dry_run(shlex.split(command)[1:], runs)
                    self.assertEqual(res.returncode, 0, res.stderr)
                    self.assertEqual(res.stderr, "")

    def test_a_wrong_target_or_scene_fails(self):
        with tempfile.TemporaryDirectory() as runs:
            self.assertNotEqual(dry_run(["runn", "SCENE=paper"], runs).returncode, 0)
            self.assertNotEqual(dry_run(["run", "SCENE=papr"], runs).stderr, "")


if __name__ == "__main__":
    unittest.main()
