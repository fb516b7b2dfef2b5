"""Every chutepost command shown in README.md and docs/*.md runs exactly as written.

The fenced shell blocks made only of chutepost commands (and shell variables) are taken
from the documents as they are and run with bash, in a directory that holds what their
names stand for: the demo's case (runs/small-particles/theta19/f0.2-G0.5-n8/vibrate, here
a smoke-scene run of the same angle and frequency), build/postproc/chutepost, meta.json
with atoms.*.txt and contacts.*.txt, and a user's my.dump, my.contacts and foreign.dump.
A document and the program cannot drift apart: a renamed option, a changed list syntax
or a path that no longer exists fails here."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import smokelib as S
from documents import shell_blocks

CASE = os.path.join("runs", "small-particles", "theta19", "f0.2-G0.5-n8", "vibrate")
FLOW = os.path.join(S.scene_dir(), "theta24", "flow")
COMMAND = re.compile(r"^(build/postproc/)?chutepost\s")
FOREIGN = "# the packing tutorial"
ASSIGNMENT = re.compile(r"^[A-Z_]+=\S+(\s+#.*)?$")


def chutepost_blocks():
    """(document, block text) of the fenced blocks made only of chutepost commands."""
    found = []
    for doc, block in shell_blocks():
        if block.startswith(FOREIGN):
            continue  # runs in the LIGGGHTS tutorial's folder: tests/smoke/test_foreign.py
        lines = [l for l in block.replace("\\\n", " ").splitlines() if l.strip()]
        commands = [l for l in lines if COMMAND.match(l.strip())]
        if commands and all(COMMAND.match(l.strip()) or ASSIGNMENT.match(l.strip()) for l in lines):
            found.append((doc, block, len(commands)))
    return found


def write_contacts_subset(src_paths, out_path):
    """The decks' contact dumps (pos id force force_normal force_tangential delta
    contactPoint) as a user's `compute pair/gran/local pos id force contactPoint` dump."""
    keep = list(range(0, 12)) + [19, 20, 21]  # pos 1-6, id 7-9, force 10-12, contactPoint 20-22
    out = []
    for path in src_paths:
        with open(path) as fh:
            lines = fh.read().splitlines()
        n = int(lines[3])
        out += lines[:8] + ["ITEM: ENTRIES " + " ".join(f"c_cpgl[{k + 1}]" for k in range(len(keep)))]
        out += [" ".join(l.split()[k] for k in keep) for l in lines[9:9 + n]]
    with open(out_path, "w") as fh:
        fh.write("\n".join(out) + "\n")


class DocumentedCommands(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        S.make("simulate", extra=["THETA=19", "FREQ=0.2", "CYCLES=2"])
        cls.tmp = tempfile.mkdtemp(prefix="vc-docs-")
        case = os.path.join(S.scene_dir(), "theta19", "f0.2-G0.5-n8", "vibrate")
        shutil.copytree(case, os.path.join(cls.tmp, CASE), ignore=shutil.ignore_patterns("restart", "*.restart"))
        os.makedirs(os.path.join(cls.tmp, "build", "postproc"))
        os.makedirs(os.path.join(cls.tmp, "bin"))
        for link in (os.path.join(cls.tmp, "build", "postproc", "chutepost"), os.path.join(cls.tmp, "bin", "chutepost")):
            os.symlink(os.path.abspath(S.CHUTEPOST), link)
        shutil.copy(os.path.join(FLOW, "meta.json"), cls.tmp)
        atoms = [S.dump_path(FLOW, s) for s in S.dump_steps(FLOW)]
        contacts = [S.dump_path(FLOW, s, "contacts") for s in S.dump_steps(FLOW, "contacts")]
        for path in atoms + contacts:
            shutil.copy(path, cls.tmp)
        with open(os.path.join(cls.tmp, "my.dump"), "w") as out:
            for path in atoms:
                with open(path) as fh:
                    out.write(fh.read())
        write_contacts_subset(contacts, os.path.join(cls.tmp, "my.contacts"))
        shutil.copy(atoms[-1], os.path.join(cls.tmp, "foreign.dump"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_documents_show_chutepost_commands(self):
        blocks = chutepost_blocks()
        docs = {doc for doc, _, _ in blocks}
        self.assertIn("README.md", docs)
        self.assertIn(os.path.join("docs", "chutepost.md"), docs)
        self.assertGreaterEqual(sum(n for _, _, n in blocks), 14)

    def test_every_documented_command_runs_as_written(self):
        env = dict(os.environ, PATH=os.path.join(self.tmp, "bin") + os.pathsep + os.environ["PATH"])
        for doc, block, _ in chutepost_blocks():
            with self.subTest(doc=doc, block=block.splitlines()[0]):
                res = subprocess.run(["bash", "-e", "-c", block], cwd=self.tmp, env=env,
                                     capture_output=True, text=True)
                self.assertEqual(res.returncode, 0, f"{doc}:\n{block}\n{res.stderr[-3000:]}")


if __name__ == "__main__":
    unittest.main()
