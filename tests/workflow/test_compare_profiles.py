"""workflow/compare_profiles.py on a profile and a copy with u_x raised by exactly 1 %:
the surface and mean velocities differ by +1.00 %, the u_x profile by 1.00 % rms, phi,
BVF, BNS and sigma_zz not at all, and against a 1 % window-to-window scatter the mean
velocity's difference is 0.71 of the widened error; a broken CSV is refused with its file and line."""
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

    def test_window_scatter_widens_the_mean_velocity_error(self):
        # 1 % faster against a window-to-window scatter of 1 %: z = 0.01 / sqrt(2 x 0.01^2)
        # = 0.71 (the blocking SEs, about 0.02 %, barely count)
        with tempfile.TemporaryDirectory() as tmp:
            fast = os.path.join(tmp, "profiles.csv")
            scaled_profiles(PROFILES, fast, 1.01)
            res = self.run_script(fast, PROFILES, "--window-scatter", "0.01")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("(1.00% of it per window, --window-scatter): u_mean differs by +0.71 of", res.stdout)
        self.assertIn("--window-scatter 0.01`", res.stdout)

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
