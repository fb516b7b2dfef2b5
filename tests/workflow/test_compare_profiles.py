"""workflow/compare_profiles.py on a profile and a copy with u_x raised by exactly 1 %:
the surface and mean velocities differ by +1.00 %, the u_x profile by 1.00 % rms, phi,
BVF, BNS and sigma_zz not at all, and against a 1 % window-to-window scatter the
velocities' differences are 0.70 of the widened error (0.35 for a window a quarter as
long); a broken CSV or scatter file is refused with its file and what was expected."""
import os
import subprocess
import sys
import tempfile
import unittest

from fabricate import scaled_profiles

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCRIPT = os.path.join(REPO, "workflow", "compare_profiles.py")
PROFILES = os.path.join(REPO, "docs", "measured", "paper-24-nv-3000", "profiles.csv")
CHUTEPOST = os.environ.get("VC_CHUTEPOST", os.path.join(REPO, "build", "postproc", "chutepost"))


class CompareProfiles(unittest.TestCase):
    def run_script(self, a, b, *extra):
        return subprocess.run([sys.executable, SCRIPT, a, b, "--theta", "24", "--chutepost", CHUTEPOST, *extra],
                              capture_output=True, text=True)

    def test_one_percent_faster(self):
        with tempfile.TemporaryDirectory() as tmp:
            fast = os.path.join(tmp, "profiles.csv")
            scaled_profiles(PROFILES, fast, 1.01)
            res = self.run_script(fast, PROFILES)
        self.assertEqual(res.returncode, 0, res.stderr)
        rows = {l.split("|")[1].strip(): l.split("|") for l in res.stdout.splitlines() if l.startswith("| ")}
        self.assertEqual(rows["u_surface"][4].strip(), "+1.00%")
        self.assertEqual(rows["u_mean (mass-weighted)"][4].strip(), "+1.00%")
        for name in ("BVF", "BNS"):
            self.assertEqual(rows[name][4].strip(), "+0.00%", name)
        self.assertEqual(rows["ux"][3].strip(), "1.00%")
        self.assertEqual(rows["phi"][3].strip(), "0.00%")
        self.assertEqual(rows["s_zz"][3].strip(), "0.00%")

    def compare_with_scatter(self, scatter, *extra):
        with tempfile.TemporaryDirectory() as tmp:
            fast, floor = os.path.join(tmp, "profiles.csv"), os.path.join(tmp, "scatter.json")
            scaled_profiles(PROFILES, fast, 1.01)
            with open(floor, "w") as f:
                f.write(scatter)
            res = self.run_script(fast, PROFILES, "--window-scatter", floor, *extra)
        return res, floor

    def test_window_scatter_widens_the_velocity_errors(self):
        # 1 % faster against a window-to-window scatter of 1 % per 200 t0 window: z =
        # 0.01 / sqrt(1.01^2 x 0.01^2 + 0.01^2) = 0.70 for u_surface and u_mean (the
        # blocking SEs, about 0.02-0.06 %, barely count); BVF keeps its SE (no widened z)
        res, _ = self.compare_with_scatter('{"window_t0": 200, "u_x": {"relative_scatter": 0.01}}')
        self.assertEqual(res.returncode, 0, res.stderr)
        rows = {l.split("|")[1].strip(): l.split("|") for l in res.stdout.splitlines() if l.startswith("| ")}
        self.assertEqual(rows["u_surface"][7].strip(), "+0.70")
        self.assertEqual(rows["u_mean (mass-weighted)"][7].strip(), "+0.70")
        self.assertEqual(rows["BVF"][7].strip(), "")
        # the blocking SEs relative to the values, run / reference: the run's u_x is 1.01
        # times the reference's, its SEs the same (scaled_profiles), so its relative SE is
        # the reference's / 1.01 (as printed, each to half its last digit)
        run_se, ref_se = (float(x.strip().rstrip("%")) for x in rows["u_mean (mass-weighted)"][6].split("/"))
        self.assertAlmostEqual(run_se, ref_se / 1.01, delta=0.001)  # each printed to 0.0005
        # per bin at most 0.70: a bin's own blocking SE only adds to the widened one
        self.assertTrue(rows["ux"][6].strip().endswith("largest 0.70"), rows["ux"])
        self.assertIn("1.00% of the velocity per 200 t0 window", res.stdout)

    def test_a_shorter_window_scatters_more(self):
        # 50 t0 windows against a 200 t0 measurement: the scatter doubles (sqrt(200 / 50)),
        # z halves to 0.01 / sqrt(1.01^2 x 0.02^2 + 0.02^2) = 0.35
        res, _ = self.compare_with_scatter('{"window_t0": 200, "u_x": {"relative_scatter": 0.01}}',
                                           "--window", "50")
        self.assertEqual(res.returncode, 0, res.stderr)
        rows = {l.split("|")[1].strip(): l.split("|") for l in res.stdout.splitlines() if l.startswith("| ")}
        self.assertEqual(rows["u_mean (mass-weighted)"][7].strip(), "+0.35")

    def test_a_scatter_file_without_its_number_is_refused(self):
        res, floor = self.compare_with_scatter('{"window_t0": 200, "u_x": {}}')
        self.assertEqual(res.returncode, 2)
        self.assertIn(f"{floor}: expected u_x.relative_scatter, a number, found none", res.stderr)

    def test_broken_csv_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "profiles.csv")
            with open(PROFILES) as src, open(bad, "w") as out:
                out.write(src.readline() + src.readline() + "1,2,three\n")
            res = self.run_script(bad, PROFILES)
        self.assertEqual(res.returncode, 2)
        self.assertIn(f"{bad}:3:", res.stderr)


if __name__ == "__main__":
    unittest.main()
