"""A foreign scene end to end (docs/chutepost.md "A foreign scene"): LIGGGHTS' packing
tutorial from Debian's liggghts-doc, regenerated with the two edits the document states,
then the document's chutepost block run exactly as written in the tutorial's folder."""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import smokelib as S

TUTORIAL = "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public/packing/in.packing"
DOC = os.path.join(S.REPO, "docs", "chutepost.md")
MARKER = "# the packing tutorial"
CONTACT_DUMP = ("dump\t\tcnt all local 5000 post/contacts_*.txt "
                + " ".join(f"c_cpgl[{k}]" for k in range(1, 13)))


def documented_block():
    with open(DOC) as fh:
        blocks = re.findall(r"```sh\n(.*?)```", fh.read(), re.S)
    found = [b for b in blocks if b.startswith(MARKER)]
    assert len(found) == 1, f"{DOC}: expected one block starting with '{MARKER}'"
    return found[0]


def edited_deck(text):
    """The tutorial with its VTK dump as text and a contact dump added."""
    vtk = re.search(r"^dump\s+dmp all custom/vtk 350 post/packing_\*\.vtk (.*)$", text, re.M)
    assert vtk, f"{TUTORIAL}: its dump line changed"
    text = text.replace(vtk.group(0), f"dump\t\tdmp all custom 5000 post/packing_*.txt {vtk.group(1).strip()}\n"
                        + CONTACT_DUMP)
    first_run = re.search(r"^pair_coeff.*$", text, re.M)
    return text.replace(first_run.group(0), first_run.group(0) + "\ncompute\t\tcpgl all pair/gran/local pos id force", 1)


class PackingTutorial(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="vc-foreign-")
        with open(TUTORIAL) as fh:
            deck = edited_deck(fh.read())
        with open(os.path.join(cls.tmp, "in.packing"), "w") as fh:
            fh.write(deck)
        os.makedirs(os.path.join(cls.tmp, "post"))
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run(["liggghts", "-in", "in.packing", "-echo", "none"], cwd=cls.tmp, env=env,
                       check=True, capture_output=True)
        os.makedirs(os.path.join(cls.tmp, "bin"))
        os.symlink(os.path.abspath(S.CHUTEPOST), os.path.join(cls.tmp, "bin", "chutepost"))
        env["PATH"] = os.path.join(cls.tmp, "bin") + os.pathsep + env["PATH"]
        cls.run_block = subprocess.run(["bash", "-e", "-c", documented_block()], cwd=cls.tmp, env=env,
                                       capture_output=True, text=True)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def out(self, name):
        return os.path.join(self.tmp, "out", name)

    def test_the_documented_block_runs(self):
        self.assertEqual(self.run_block.returncode, 0, self.run_block.stderr)

    def test_profiles_in_pascal_and_the_volume_is_all_there(self):
        with open(self.out("profiles.json")) as fh:
            summary = json.load(fh)
        self.assertEqual(summary["units"]["stress"], "Pa")
        self.assertEqual(summary["units"]["density_source"], "--density")
        with open(self.out("profiles.csv")) as fh:
            rows = list(csv.DictReader(fh))
        # volume of the spheres in the bins (and the share below the floor) = all spheres
        with open(os.path.join(self.tmp, "post", "packing_70000.txt")) as fh:
            lines = fh.read().splitlines()
        head = lines[8].split()[2:]
        radius = [float(l.split()[head.index("radius")]) for l in lines[9:]]
        total = sum(4 / 3 * math.pi * r ** 3 for r in radius)
        binned = sum(float(r["phi"]) for r in rows) * 0.1 * 0.1 * 0.01
        below = summary["volume_fraction_below_zmin"]
        self.assertAlmostEqual(binned / (1 - below), total, delta=2e-3 * total)

    def test_network_and_vtk_files(self):
        with open(self.out("network.csv")) as fh:
            row = next(csv.DictReader(fh))
        self.assertGreater(float(row["coordination"]), 3.0)  # a relaxed dense packing
        self.assertTrue(os.path.exists(self.out(os.path.join("vtk", "particles.pvd"))))
        self.assertTrue(os.path.exists(self.out(os.path.join("vtk", "network.pvd"))))


if __name__ == "__main__":
    unittest.main()
