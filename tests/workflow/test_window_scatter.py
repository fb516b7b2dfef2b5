"""workflow/window_scatter.py on flow-history CSVs whose window means are known: a flow
alternating between two speeds window by window has the scatter of those means, not of
its 10 t0 rows; windows before --from do not count; fewer than three windows, or a CSV
that is not a flow history, are refused with the file and what was expected."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

from vibrochute.window_scatter import WindowScatter, load

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "workflow", "window_scatter.py")


def history(path, speed, t_end, every=10.0):
    """A flow-history CSV: the mean u_x of each `every` t0 window is speed(t)."""
    with open(path, "w") as f:
        f.write("t,ux_mean,ke_pp\n")
        t = every
        while t <= t_end + 1e-9:
            f.write(f"{t:g},{speed(t):.9g},1\n")
            t += every


class MeasureScript(unittest.TestCase):
    def measure(self, speed, t_end, *extra):
        with tempfile.TemporaryDirectory() as tmp:
            csv, out = os.path.join(tmp, "history.csv"), os.path.join(tmp, "scatter.json")
            history(csv, speed, t_end)
            res = subprocess.run([sys.executable, SCRIPT, csv, "--scene", "paper", "--theta", "24",
                                  "--window", "200", "--out", out, *extra], capture_output=True, text=True)
            data, report = None, ""
            if res.returncode == 0:
                with open(out) as f:
                    data = json.load(f)
                with open(out[:-5] + ".md") as f:
                    report = f.read()
        return res, data, report, csv

    def test_scatter_of_the_window_means(self):
        # 10 at rest-like start (0-400 t0, left out by --from 600), then windows alternating
        # 11 and 11.2 (rows inside a window wiggle by +-0.5 about its mean): window means
        # 11, 11.2, 11, 11.2 -> sd 0.11547, relative 1.0392 %
        def speed(t):
            if t <= 400:
                return 10.0
            window = int((t - 400 - 1e-9) // 200)
            wiggle = 0.5 if int(t // 10) % 2 else -0.5
            return (11.0 if window % 2 == 0 else 11.2) + wiggle
        res, data, report, _ = self.measure(speed, 1200, "--from", "600")
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertEqual(data["windows"], 4)
        self.assertAlmostEqual(data["sources"][0]["u_x"]["mean"], 11.1, places=9)
        self.assertAlmostEqual(data["sources"][0]["u_x"]["sd"], math.sqrt(4 * 0.1 ** 2 / 3), places=9)
        self.assertEqual(data["u_x"]["dof"], 3)
        self.assertAlmostEqual(data["u_x"]["relative_scatter"], math.sqrt(4 * 0.1 ** 2 / 3) / 11.1, places=9)
        self.assertEqual(data["window_t0"], 200)
        self.assertIn("| 400-600 | 11 |", report)
        self.assertIn("**1.04%** of the mean per 200 t0 window", report)

    def test_several_runs_pool_their_relative_scatters_about_their_own_means(self):
        # A: 11, 11.2, 11, 11.2 (relative sd sA over 3 dof); B, twice as slow, 5 then 5.5
        # (relative sd sB over 1 dof): the pooled scatter sqrt((3 sA^2 + sB^2) / 4), not
        # the scatter of all six means about one mean (which the speeds' difference sets)
        def alternating(low, high):
            return lambda t: 10.0 if t <= 400 else (low if int((t - 400 - 1e-9) // 200) % 2 == 0 else high)
        with tempfile.TemporaryDirectory() as tmp:
            a, b, out = (os.path.join(tmp, n) for n in ("a.csv", "b.csv", "s.json"))
            history(a, alternating(11.0, 11.2), 1200)
            history(b, alternating(5.0, 5.5), 800)
            run = lambda *extra: subprocess.run([sys.executable, SCRIPT, a, b, "--scene", "paper", "--theta", "19",  # noqa: E731
                                                 "--window", "200", "--out", out, *extra], capture_output=True, text=True)
            res = run("--from", "600,600")
            self.assertEqual(res.returncode, 0, res.stderr)
            with open(out) as f:
                data = json.load(f)
            s_a, s_b = math.sqrt(4 * 0.1 ** 2 / 3) / 11.1, math.sqrt(2 * 0.25 ** 2) / 5.25
            self.assertAlmostEqual(data["u_x"]["relative_scatter"], math.sqrt((3 * s_a ** 2 + s_b ** 2) / 4), places=9)
            self.assertEqual((data["u_x"]["dof"], data["windows"]), (4, 6))
            self.assertEqual([x["windows"] for x in data["sources"]], [4, 2])
            # one time for all sources is the same; a count that matches neither is refused
            self.assertEqual(run("--from", "600").returncode, 0)
            res = run("--from", "600,600,600")
            self.assertEqual(res.returncode, 2)
            self.assertIn("--from 600,600,600: expected one time or 2 (one per source), found 3", res.stderr)
            # a run given twice would count its windows twice
            res = subprocess.run([sys.executable, SCRIPT, a, b, a, "--scene", "paper", "--theta", "19",
                                  "--from", "600", "--window", "200", "--out", out], capture_output=True, text=True)
            self.assertEqual(res.returncode, 2)
            self.assertIn(f"{a}: given more than once, expected each run once", res.stderr)
            # a run with a single window has no scatter to pool
            res = run("--from", "600,800")
            self.assertEqual(res.returncode, 2)
            self.assertIn(f"{b}: 1 window(s) of 200 t0 ending at 800 t0 or later, expected at least 2", res.stderr)

    def test_too_few_windows_are_refused(self):
        res, _, _, csv = self.measure(lambda t: 11.0, 700, "--from", "600")
        self.assertEqual(res.returncode, 2)
        self.assertIn(f"{csv}: 1 window(s) of 200 t0 ending at 600 t0 or later, expected at least 3",
                      res.stderr)

    def test_a_file_that_is_not_a_flow_history(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.csv")
            with open(bad, "w") as f:
                f.write("t,ux\n10,1\n")
            res = subprocess.run([sys.executable, SCRIPT, bad, "--scene", "paper", "--theta", "24",
                                  "--from", "200", "--out", os.path.join(tmp, "s.json")],
                                 capture_output=True, text=True)
        self.assertEqual(res.returncode, 2)
        self.assertIn(f"{bad}:1: expected the header t,ux_mean,ke_pp", res.stderr)


class Widening(unittest.TestCase):
    """vibrochute/window_scatter.py: the SE of a window mean widened in quadrature by the
    scene's relative scatter, scaled to the window's length."""

    def test_the_measured_window_length(self):
        s = WindowScatter(0.01, 200.0, "x.json")
        self.assertAlmostEqual(s.widen(10.0, 0.05, 200.0), math.hypot(0.05, 0.1), places=12)

    def test_a_shorter_window_scatters_more_a_longer_one_not_less(self):
        s = WindowScatter(0.01, 200.0, "x.json")
        self.assertAlmostEqual(s.relative_for(50.0), 0.02, places=12)
        self.assertAlmostEqual(s.relative_for(800.0), 0.01, places=12)

    def test_a_single_frame_is_refused(self):
        with self.assertRaisesRegex(ValueError, "a sample window of 0 t0"):
            WindowScatter(0.01, 200.0, "x.json").relative_for(0.0)

    def test_a_scatter_that_is_not_a_positive_number_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "s.json")
            for text, said in (('{"window_t0": 200, "u_x": {"relative_scatter": -0.01}}',
                                "expected u_x.relative_scatter > 0, found -0.01"),
                               ('{"window_t0": "long", "u_x": {"relative_scatter": 0.01}}',
                                "expected window_t0, a number, found none"),
                               ('{bad', "expected a window-scatter JSON")):
                with open(path, "w") as f:
                    f.write(text)
                with self.assertRaisesRegex(ValueError, f"^{path}: {said}"):
                    load(path)


class PerAngle(unittest.TestCase):
    """Measurements at several angles: a case takes its own angle's, else the first (the
    scene's main one); given comma-separated, or found beside the scene's main file."""

    def scatter(self, tmp, name, relative, theta):
        path = os.path.join(tmp, name)
        with open(path, "w") as f:
            json.dump({"window_t0": 200, "u_x": {"relative_scatter": relative}, "theta": theta}, f)
        return path

    def test_each_angle_its_own_else_the_first(self):
        from vibrochute.window_scatter import ScatterSet, choose
        with tempfile.TemporaryDirectory() as tmp:
            both = choose("paper", ",".join((self.scatter(tmp, "a.json", 0.003, 24),
                                             self.scatter(tmp, "b.json", 0.02, 19))))
        self.assertIsInstance(both, ScatterSet)
        self.assertEqual([both.for_angle(t).relative for t in (19.0, 24.0, 22.0, None)], [0.02, 0.003, 0.003, 0.003])
        self.assertIn("0.30% of the velocity per 200 t0 window", both.describe())
        self.assertIn("2.00% of the velocity per 200 t0 window", both.describe())
        self.assertIn("each applied at its own angle, at any other the first", both.describe())
        with tempfile.TemporaryDirectory() as tmp:
            one = choose("paper", self.scatter(tmp, "a.json", 0.003, 24))
        self.assertIsInstance(one, WindowScatter)
        self.assertIs(one.for_angle(19.0), one)

    def test_the_scenes_own_files(self):
        from vibrochute import window_scatter as ws
        with tempfile.TemporaryDirectory() as tmp:
            main = self.scatter(tmp, "window-scatter-x.json", 0.003, 24)
            self.scatter(tmp, "window-scatter-x-19.json", 0.02, 19)
            real = ws.scene_file
            ws.scene_file = lambda scene: main
            try:
                found = ws.choose("x")
            finally:
                ws.scene_file = real
        self.assertEqual([s.theta for s in found.scatters], [24.0, 19.0])


if __name__ == "__main__":
    unittest.main()
