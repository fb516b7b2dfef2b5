"""chutepost as a user runs it, on dumps of the project's decks: text, gzip and binary
copies of the same frames give identical profiles; bad input exits with the bad-data
code and names file and line; usage errors exit with their own code; a truncated last
frame is skipped with a warning."""
import gzip
import json
import os
import shutil
import struct
import subprocess
import tempfile
import unittest

import smokelib as S

FLOW = os.path.join(S.scene_dir(), "theta24", "flow")


def chutepost(*args):
    return subprocess.run([S.CHUTEPOST, *args], capture_output=True, text=True)


def write_binary(text_path, bin_path, columns):
    """The LIGGGHTS 3.8 binary layout of a one-frame text dump."""
    step, cols = S.read_text_atoms(text_path)
    n = len(cols["id"])
    with open(bin_path, "wb") as fh:
        fh.write(struct.pack("<qqi6i6d", step, n, 0, 0, 0, 0, 0, 1, 3, 0, 6, 0, 4, -3, 40))
        fh.write(struct.pack("<ii", len(columns), 1))
        fh.write(struct.pack("<i", n * len(columns)))
        for i in range(n):
            fh.write(struct.pack(f"<{len(columns)}d", *[cols[c][i] for c in columns]))


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-cli-")
        self.meta = os.path.join(FLOW, "meta.json")
        self.atoms = [S.dump_path(FLOW, s) for s in S.dump_steps(FLOW)]
        self.contacts = [S.dump_path(FLOW, s, "contacts") for s in S.dump_steps(FLOW, "contacts")]

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def profiles(self, name, atoms, *extra):
        out = os.path.join(self.tmp, name + ".csv")
        res = chutepost("profiles", "--meta", self.meta, "-o", out, *atoms, *extra)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(out) as fh:
            return fh.read()

    def test_text_gzip_and_binary_give_identical_profiles(self):
        columns = S.load_meta(FLOW)["atom_columns"]
        gz, binary = [], []
        for path in self.atoms:
            base = os.path.join(self.tmp, os.path.basename(path))
            with open(path, "rb") as src, gzip.open(base + ".gz", "wb") as dst:
                dst.write(src.read())
            gz.append(base + ".gz")
            write_binary(path, base.replace(".txt", ".bin"), columns)
            binary.append(base.replace(".txt", ".bin"))
        plain = self.profiles("plain", self.atoms, "--contacts", *self.contacts)
        self.assertEqual(self.profiles("gz", gz, "--contacts", *self.contacts), plain)
        self.assertEqual(self.profiles("bin", binary, "--contacts", *self.contacts), plain)
        self.assertEqual(self.profiles("shuffled", self.atoms[::-1], "--contacts", *self.contacts), plain)

    def test_bad_data_names_file_and_line(self):
        bad = os.path.join(self.tmp, "atoms.bad.txt")
        with open(self.atoms[0]) as fh:
            lines = fh.read().splitlines(True)
        lines[12] = lines[12].replace(" ", " oops ", 1)
        with open(bad, "w") as fh:
            fh.writelines(lines)
        res = chutepost("profiles", "--meta", self.meta, "-o", os.path.join(self.tmp, "x.csv"), bad)
        self.assertEqual(res.returncode, 3, res.stderr)
        self.assertIn(f"{bad}:13: expected 16 fields, found 17", res.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x.csv")))

    def test_usage_errors_have_their_own_exit_code(self):
        self.assertEqual(chutepost("profiles", "--no-such-option").returncode, 2)
        res = chutepost("profiles", self.atoms[0])  # no meta: inclination unknown
        self.assertEqual(res.returncode, 2)
        self.assertIn("give --dt or --meta", res.stderr)
        self.assertEqual(chutepost("profiles", "--meta", self.meta, os.path.join(self.tmp, "none*")).returncode, 2)

    def test_a_block_of_no_frames_is_refused_by_every_subcommand(self):
        for command in ("profiles", "network", "steady"):
            for bad in ("0", "-3", "2.5", "ten"):
                res = chutepost(command, "--run", FLOW, "-o", os.path.join(self.tmp, "x.csv"),
                                "--frames-per-block", bad)
                self.assertEqual(res.returncode, 2, f"{command} --frames-per-block {bad}: {res.stderr}")
                self.assertIn("expected a whole number >= 1", res.stderr)

    def test_network_takes_the_friction_from_meta_json(self):
        out = os.path.join(self.tmp, "net.csv")
        res = chutepost("network", "--run", FLOW, "-o", out)
        self.assertEqual(res.returncode, 0, res.stderr)
        # a foreign run without it must say so rather than assume 0.5
        with open(self.meta) as fh:
            meta = json.load(fh)
        del meta["derived"]["mu"]
        bare = os.path.join(self.tmp, "meta.json")
        with open(bare, "w") as fh:
            json.dump(meta, fh)
        res = chutepost("network", "--meta", bare, "--contacts", *self.contacts, "-o", out, *self.atoms)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("give --mu", res.stderr)

    def test_truncated_last_frame_is_skipped_with_a_warning(self):
        cut = os.path.join(self.tmp, "cut")
        os.makedirs(cut)
        for p in self.atoms:
            shutil.copy(p, cut)
        last = os.path.join(cut, os.path.basename(self.atoms[-1]))
        with open(last, "r+b") as fh:
            fh.truncate(os.path.getsize(last) // 2)
        out = os.path.join(self.tmp, "cut.csv")
        res = chutepost("profiles", "--meta", self.meta, "-o", out, os.path.join(cut, "atoms.*"))
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("skipped a truncated last frame", res.stderr)
        import json
        with open(out.replace(".csv", ".json")) as fh:
            self.assertEqual(json.load(fh)["frames_used"], len(self.atoms) - 1)

    def test_info_lists_frames_and_columns(self):
        res = chutepost("info", *self.atoms[:2], self.contacts[0])
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("atoms (text), 1 frame(s)", res.stdout)
        self.assertIn("columns: id type x y z vx vy vz omegax", res.stdout)
        self.assertIn("local (text)", res.stdout)
        self.assertIn("3 file(s), 3 frame(s)", res.stdout)


if __name__ == "__main__":
    unittest.main()
