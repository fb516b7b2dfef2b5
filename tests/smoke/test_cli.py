"""chutepost as a user runs it, on dumps of the project's decks: text, gzip and binary
copies of the same frames give identical profiles; bad input exits with the bad-data
code and names file and line; usage errors exit with their own code; a truncated last
frame is skipped with a warning."""
import csv
import gzip
import math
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
        plain = self.profiles("plain", self.atoms, "--contacts", ",".join(self.contacts))
        self.assertEqual(self.profiles("gz", gz, "--contacts", ",".join(self.contacts)), plain)
        self.assertEqual(self.profiles("bin", binary, "--contacts", ",".join(self.contacts)), plain)
        self.assertEqual(self.profiles("shuffled", self.atoms[::-1], "--contacts", ",".join(self.contacts)), plain)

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

    def edited(self, name, line_no, text):
        """A copy of the first dump with line line_no (1-based) replaced."""
        with open(self.atoms[0]) as fh:
            lines = fh.read().splitlines()
        lines[line_no - 1] = text(lines[line_no - 1])
        path = os.path.join(self.tmp, name)
        with open(path, "w") as fh:
            fh.write("\n".join(lines) + "\n")
        return path

    def test_a_count_the_file_cannot_hold_is_refused_with_file_and_line(self):
        huge = self.edited("huge.txt", 4, lambda l: "1000000000000")
        with open(huge, "rb") as src, gzip.open(huge + ".gz", "wb") as dst:
            dst.write(src.read())
        for path in (huge, huge + ".gz"):
            res = chutepost("profiles", "--meta", self.meta, "-o", os.path.join(self.tmp, "x.csv"), path)
            self.assertEqual(res.returncode, 3, res.stderr)
            self.assertIn(f"{path}:4: expected a count the rest of the file can hold", res.stderr)
            self.assertNotIn("internal error", res.stderr)

    def test_info_says_what_profiles_would_say(self):
        bad = self.edited("nan.txt", 12, lambda l: " ".join(l.split()[:2] + ["nan"] + l.split()[3:]))
        quick = chutepost("info", bad)
        self.assertEqual(quick.returncode, 0)
        self.assertIn("headers only: values were not parsed", quick.stdout)
        checked = chutepost("info", "--check", bad)
        prof = chutepost("profiles", "--meta", self.meta, "-o", os.path.join(self.tmp, "x.csv"), bad)
        self.assertEqual((checked.returncode, prof.returncode), (3, 3))
        self.assertIn(f"{bad}:12: expected x (finite number), found 'nan'", checked.stderr)
        self.assertIn(f"{bad}:12: expected x (finite number), found 'nan'", prof.stderr)
        word = self.edited("word.txt", 12, lambda l: " ".join(l.split()[:5] + ["fast"] + l.split()[6:]))
        self.assertEqual(chutepost("info", "--check", word).returncode, 3)
        good = chutepost("info", "--check", *self.atoms)
        self.assertEqual(good.returncode, 0, good.stderr)
        self.assertIn("read value by value", good.stdout)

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
        res = chutepost("network", "--meta", bare, "--contacts", ",".join(self.contacts), "-o", out, *self.atoms)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("give --mu", res.stderr)

    def network(self, name, *args):
        out = os.path.join(self.tmp, name + ".csv")
        res = chutepost("network", "-o", out, *args)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(out) as fh:
            stats = list(csv.DictReader(fh))
        with open(os.path.join(self.tmp, name + "_segments.csv")) as fh:
            segments = list(csv.DictReader(fh))
        return stats, segments

    def test_network_picture_is_the_frame_nearest_the_mean_load(self):
        # The picture is drawn in a second pass over the dumps: it must show the frame
        # whose total f_n (contacts x mean f_n, each frame analysed alone) is nearest the
        # mean of the frames analysed (those from --from on), with that frame's own
        # contacts.
        steps = S.dump_steps(FLOW, "contacts")
        self.assertGreaterEqual(len(steps), 5)
        loads, alone = {}, {}
        for step in steps:
            stats, segments = self.network(f"one{step}", "--meta", self.meta, "--contacts",
                                           S.dump_path(FLOW, step, "contacts"), S.dump_path(FLOW, step))
            loads[step] = float(stats[0]["contacts"]) * float(stats[0]["mean_fn"])
            alone[step] = segments
        self.assertGreater(max(loads.values()) - min(loads.values()), 0.01 * max(loads.values()))
        dt = S.load_meta(FLOW)["dt"]
        not_last = 0  # starts whose picture is not simply the last frame
        for first in steps[:len(steps) // 2 + 1]:
            used = [s for s in steps if s >= first]
            mean = sum(loads[s] for s in used) / len(used)
            nearest = min(used, key=lambda s: abs(loads[s] - mean))
            not_last += nearest != used[-1]
            _, segments = self.network(f"from{first}", "--from", repr(first * dt), "--run", FLOW)
            self.assertEqual({int(r["step"]) for r in segments}, {nearest}, f"--from step {first}")
            self.assertEqual([r["fn"] for r in segments], [r["fn"] for r in alone[nearest]])
        self.assertGreater(not_last, 0, "the frames cannot tell the nearest-to-mean frame from the last")

    def test_profiles_and_network_start_at_the_steady_start(self):
        # --from-steady (what make passes a CYCLES=auto case) leaves out the frames before
        # the steady start in the networks as in the profiles: a transient must not enter
        steps = S.dump_steps(FLOW, "contacts")
        self.assertGreaterEqual(len(steps), 3)
        mid = steps[len(steps) // 2]
        steady = os.path.join(self.tmp, "steady.json")
        with open(steady, "w") as fh:
            json.dump({"steady": True, "from_first_time": mid * S.load_meta(FLOW)["dt"]}, fh)
        prof = os.path.join(self.tmp, "p.csv")
        res = chutepost("profiles", "--run", FLOW, "-o", prof, "--from-steady", steady)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "p.json")) as fh:
            summary = json.load(fh)
        kept = len([s for s in steps if s >= mid])
        self.assertEqual((summary["first_step"], summary["frames_used"]), (mid, kept))
        net = os.path.join(self.tmp, "net.csv")
        res = chutepost("network", "--run", FLOW, "-o", net, "--from-steady", steady)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(net) as fh:
            self.assertEqual(sum(int(row["frames"]) for row in csv.DictReader(fh)), kept)
        # a run found not steady, or a file that is not chutepost steady's, is refused
        for content, message in (({"steady": False, "from_first_time": 0}, "not steady"),
                                 ({"steady": True}, "expected a number from_first_time")):
            with open(steady, "w") as fh:
                json.dump(content, fh)
            for command in ("profiles", "network"):
                res = chutepost(command, "--run", FLOW, "-o", net, "--from-steady", steady)
                self.assertEqual(res.returncode, 3, res.stderr)
                self.assertIn(message, res.stderr)
                self.assertIn(steady, res.stderr)

    def test_each_series_has_its_own_tolerance_and_at_rest_bound(self):
        # the equivalence test's per-series settings (cmd_steady.cpp): KE twice rel_tol,
        # BVF at most 0.005, velocities at rest below 1e-3 and KE below 1e-5
        series = os.path.join(self.tmp, "tol-series.csv")
        opts = ["--frames-per-block", "2", "--min-window", "2", "--bulk-series", series]
        res = chutepost("steady", "--run", FLOW, "-o", os.path.join(self.tmp, "tol.csv"), *opts, "--rel-tol", "0.1")
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "tol.json")) as fh:
            tests = json.load(fh)["tests"]
        self.assertEqual({k: v["tolerance"] for k, v in tests.items()},
                         {"u_surface": 0.1, "u_mean": 0.1, "bvf": 0.005, "ke": 0.2})
        self.assertFalse(any(v["at_rest"] for v in tests.values()))  # a flowing bed
        # the same frames with the velocities of a bed at rest (u_x below 1e-3) and the KE
        # of a flowing one: the velocities are at rest, the KE is not
        with open(series) as fh:
            lines = fh.read().splitlines()
        header = lines[1].split(",")
        iu, im = header.index("u_surface"), header.index("u_mean")
        rows = []
        for k, line in enumerate(lines[2:]):
            cells = line.split(",")
            cells[iu], cells[im] = repr(5e-4 + 1e-5 * (k % 3)), repr(-2e-4)
            rows.append(",".join(cells))
        empty = os.path.join(self.tmp, "at-rest")
        os.makedirs(empty)
        shutil.copy(self.meta, empty)
        with open(os.path.join(empty, "series.csv"), "w") as fh:
            fh.write("\n".join(lines[:2] + rows) + "\n")
        res = chutepost("steady", "--run", empty, "-o", os.path.join(self.tmp, "rest.csv"), "--frames-per-block", "2",
                        "--min-window", "2", "--bulk-series", os.path.join(empty, "series.csv"), "--rel-tol", "0.1")
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "rest.json")) as fh:
            tests = json.load(fh)["tests"]
        self.assertEqual({k: v["at_rest"] for k, v in tests.items()},
                         {"u_surface": True, "u_mean": True, "bvf": False, "ke": False})

    def test_a_kept_bulk_series_stands_in_for_dumps_that_are_gone(self):
        # CYCLES=auto keeps chutepost steady's per-frame series beside the run, so that a
        # run carried to another machine with its restart but not its early dumps is
        # judged on its whole history
        series = os.path.join(self.tmp, "series.csv")
        opts = ["--frames-per-block", "2", "--min-window", "2", "--bulk-series", series]
        res = chutepost("steady", "--run", FLOW, "-o", os.path.join(self.tmp, "full.csv"), *opts)
        self.assertEqual(res.returncode, 0, res.stderr)
        steps = S.dump_steps(FLOW)
        with open(series) as fh:
            lines = fh.read().splitlines()
        self.assertEqual([int(x.split(",")[0]) for x in lines[2:]], steps)
        # the same run with its first half of dumps gone
        run = os.path.join(self.tmp, "run")
        os.makedirs(os.path.join(run, "dumps"))
        shutil.copy(self.meta, run)
        kept = steps[len(steps) // 2:]
        for step in kept:
            for prefix in ("atoms", "contacts"):
                src = S.dump_path(FLOW, step, prefix)
                os.symlink(src, os.path.join(run, "dumps", os.path.basename(src)))
        res = chutepost("steady", "--run", run, "-o", os.path.join(self.tmp, "trim.csv"), *opts)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "full.csv")) as a, open(os.path.join(self.tmp, "trim.csv")) as b:
            self.assertEqual(a.read(), b.read())
        with open(os.path.join(self.tmp, "trim.json")) as fh:
            trim = json.load(fh)
        dt = S.load_meta(FLOW)["dt"]
        self.assertAlmostEqual(trim["first_dumped_time"], kept[0] * dt, places=9)
        self.assertEqual(trim["frames"], len(steps))
        # without the series the trimmed run is judged on what is left
        res = chutepost("steady", "--run", run, "-o", os.path.join(self.tmp, "bare.csv"),
                        *opts[:4])
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "bare.json")) as fh:
            self.assertEqual(json.load(fh)["frames"], len(kept))
        # a run resumed from its restart that has not dumped yet: the series alone
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        shutil.copy(self.meta, empty)
        res = chutepost("steady", "--run", empty, "-o", os.path.join(self.tmp, "none.csv"), *opts)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(self.tmp, "none.json")) as fh:
            none = json.load(fh)
        self.assertEqual((none["frames"], none["first_dumped_time"]), (len(steps), None))
        res = chutepost("steady", "--run", empty, "-o", os.path.join(self.tmp, "none.csv"), *opts[:4])
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("no atom dumps", res.stderr)
        # a time step that differs in its last digits (another build's printout) is the same
        with open(series, "w") as fh:
            fh.write("\n".join([lines[0].replace("dt=0.0001 ", "dt=0.00010000000000000003 ")] + lines[1:]) + "\n")
        self.assertIn("dt=0.0001 ", lines[0])
        res = chutepost("steady", "--run", run, "-o", os.path.join(self.tmp, "x.csv"), *opts)
        self.assertEqual(res.returncode, 0, res.stderr)
        # one written before the definition's version was recorded is of version 1
        with open(series, "w") as fh:
            fh.write("\n".join([lines[0].replace("bulk=1 ", "")] + lines[1:]) + "\n")
        self.assertIn("bulk=1 ", lines[0])
        res = chutepost("steady", "--run", run, "-o", os.path.join(self.tmp, "x.csv"), *opts)
        self.assertEqual(res.returncode, 0, res.stderr)
        # a series written under other settings, or malformed, is refused with file and line
        for line, edit, message in ((1, lambda x: x.replace("flow_types=", "flow_types=9/"), ":1: expected the settings of this run"),
                                    (3, lambda x: x.replace(",", ";", 1), ":3: expected 6 fields"),
                                    (4, lambda x: "1," + x.split(",", 1)[1], ":4: expected a step above")):
            bad = list(lines)
            bad[line - 1] = edit(bad[line - 1])
            with open(series, "w") as fh:
                fh.write("\n".join(bad) + "\n")
            res = chutepost("steady", "--run", run, "-o", os.path.join(self.tmp, "x.csv"), *opts)
            self.assertEqual(res.returncode, 3, res.stderr)
            self.assertIn(series + message, res.stderr)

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



# SI: 4 mm glass beads (2500 kg/m^3) under 9.80665 m/s^2
D_SI, RHO_SI, G_SI = 0.004, 2500.0, 9.80665


def write_si(text_path, out_path, keep_mass=True):
    """The same frame in SI: lengths x d, velocities x sqrt(g d), forces x m g, masses m."""
    step, cols = S.read_text_atoms(text_path)
    mass = RHO_SI * math.pi / 6 * D_SI ** 3
    scale = {"x": D_SI, "y": D_SI, "z": D_SI, "radius": D_SI, "mass": mass,
             "vx": math.sqrt(G_SI * D_SI), "vy": math.sqrt(G_SI * D_SI), "vz": math.sqrt(G_SI * D_SI),
             "omegax": math.sqrt(G_SI / D_SI), "omegay": math.sqrt(G_SI / D_SI), "omegaz": math.sqrt(G_SI / D_SI),
             "fx": mass * G_SI, "fy": mass * G_SI, "fz": mass * G_SI}
    names = [n for n in cols if keep_mass or n != "mass"]
    with open(text_path) as fh:
        box = fh.read().splitlines()[5:8]
    lines = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(cols["id"])),
             "ITEM: BOX BOUNDS pp pp fm"]
    lines += [" ".join(repr(float(v) * D_SI) for v in row.split()) for row in box]
    lines.append("ITEM: ATOMS " + " ".join(names))
    for i in range(len(cols["id"])):
        lines.append(" ".join(repr(cols[n][i] * scale.get(n, 1.0)) for n in names))
    with open(out_path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


class Units(unittest.TestCase):
    """A dump in SI gives the same profiles in SI units: stresses in Pa."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="vc-units-")
        self.meta = S.load_meta(FLOW)
        self.atoms = [S.dump_path(FLOW, s) for s in S.dump_steps(FLOW)]

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_profiles(self, name, atoms, *args):
        out = os.path.join(self.tmp, name + ".csv")
        res = chutepost("profiles", "-o", out, "--no-contacts", "--theta", str(self.meta["theta"]),
                        "--flow-types", "2", *args, *atoms)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(out) as fh:
            rows = list(csv.DictReader(fh))
        with open(os.path.join(self.tmp, name + ".json")) as fh:
            return rows, json.load(fh), res.stderr

    def si_atoms(self, keep_mass=True):
        out = []
        for path in self.atoms:
            dst = os.path.join(self.tmp, ("m-" if keep_mass else "n-") + os.path.basename(path))
            write_si(path, dst, keep_mass)
            out.append(dst)
        return out

    def test_si_dump_gives_stresses_in_pascal(self):
        dt = self.meta["dt"]
        lj, lj_sum, _ = self.run_profiles("lj", self.atoms, "--dt", repr(dt), "--base-top",
                                          repr(self.meta["base_top"]))
        si, si_sum, _ = self.run_profiles("si", self.si_atoms(), "--units", "si", "--dt",
                                          repr(dt * math.sqrt(D_SI / G_SI)), "--base-top",
                                          repr(self.meta["base_top"] * D_SI), "--dz", repr(D_SI))
        self.assertEqual(si_sum["units"]["stress"], "Pa")
        self.assertEqual(si_sum["units"]["gravity"], G_SI)
        self.assertEqual(lj_sum["units"]["stress"], "m g / d^2")
        pascal = RHO_SI * math.pi / 6 * G_SI * D_SI  # one m g / d^2 of these beads, in Pa
        self.assertEqual(len(lj), len(si))
        checked = 0
        for a, b in zip(lj, si):
            for key, unit in (("mop_zz", pascal), ("sk_zz", pascal), ("sk_xz", pascal), ("phi", 1.0),
                              ("ux", math.sqrt(G_SI * D_SI))):
                x, y = float(a[key]), float(b[key])
                if math.isfinite(x):
                    self.assertAlmostEqual(y, x * unit, delta=1e-9 * abs(x * unit) + 1e-12, msg=f"{key} z {a['z_mid']}")
                    checked += 1
        self.assertGreater(checked, 20)

    def test_masses_from_a_default_density_are_announced(self):
        rows, summary, err = self.run_profiles("withmass", [self.atoms[0]], "--dt", "1e-4", "--base-top", "4")
        self.assertNotIn("no mass column", err)  # the dump has masses
        bare = os.path.join(self.tmp, "bare.txt")
        write_si(self.atoms[0], bare, keep_mass=False)
        res = chutepost("profiles", "-o", os.path.join(self.tmp, "si.csv"), "--no-contacts", "--units", "si",
                        "--flow-types", "2",
                        "--theta", "24", "--dt", "1e-5", "--base-top", "0.016", "--dz", "0.004", bare)
        self.assertEqual(res.returncode, 2)
        self.assertIn("give --density (kg/m^3)", res.stderr)
        # lj units without a mass column: the default density, said so
        lj_bare = os.path.join(self.tmp, "lj-bare.txt")
        with open(self.atoms[0]) as fh:
            lines = fh.read().splitlines()
        head = lines[8].split()
        k = head.index("mass") - 2
        with open(lj_bare, "w") as fh:
            fh.write("\n".join(lines[:8] + [" ".join(h for h in head if h != "mass")] +
                               [" ".join(v for j, v in enumerate(l.split()) if j != k) for l in lines[9:]]) + "\n")
        rows, summary, err = self.run_profiles("ljbare", [lj_bare], "--dt", "1e-4", "--base-top", "4")
        self.assertIn("no mass column", err)
        self.assertTrue(any("no mass column" in w for w in summary["warnings"]))
        self.assertEqual(summary["units"]["density_source"], "default 6/pi (lj units, m = 1 for d = 1)")


if __name__ == "__main__":
    unittest.main()
