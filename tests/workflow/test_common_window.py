"""vibrochute/common_window.py on fabricated bulk series: a preset's case and the
reference's are compared over the overlap of their sampled windows only, as cycle means
of whole dumped cycles: a preset 10 % faster after 50 t0 and sampled over 0-100 t0,
against a reference sampled over 50-150 t0, differs by 10 % over 50-100 t0 (by 5 % if its
whole window counted); a window that ends on a cycle's last phase frame keeps that cycle;
a cycle with a phase frame missing (or one phase twice) does not count; windows that do
not overlap, too few cycles and unreadable files are said so, naming the file."""
import json
import os
import tempfile
import unittest

from vibrochute import common_window
from vibrochute.window_scatter import WindowScatter

PERIOD_STEPS, NPHASE, DT = 1000, 4, 1e-3  # f = 1: one cycle per t0


def case(d, speed, window, skip_cycle=None, theta="24"):
    """A vibrated stage: its meta, profiles.json window (t0, first to last frame) and bulk
    series (speed(t) at each phase frame of every cycle from 0 to 200 t0; in skip_cycle
    phase 1 missing and phase 2 twice)."""
    os.makedirs(d, exist_ok=True)
    meta = {"stage": "vibrate", "params": {"theta": theta}, "dt": DT,
            "vibration": {"period_steps": PERIOD_STEPS, "nphase": NPHASE, "dt": DT, "freq": 1.0}}
    with open(os.path.join(d, "meta.json"), "w") as f:
        json.dump(meta, f)
    with open(os.path.join(d, "profiles.json"), "w") as f:
        json.dump({"first_step": round(window[0] / DT), "last_step": round(window[1] / DT)}, f)
    with open(os.path.join(d, "bulk_series.csv"), "w") as f:
        f.write("# chutepost steady bulk series; settings: fabricated\nstep,time,u_surface,u_mean,bvf,ke\n")
        for c in range(200):
            for k in ([0, 2, 2, 3] if c == skip_cycle else range(NPHASE)):
                step = c * PERIOD_STEPS + k * PERIOD_STEPS // NPHASE
                # a phase wiggle that averages out over a whole cycle
                u = speed(step * DT) * (1 + 0.1 * (-1) ** k) + 0.001 * (c % 3)
                f.write(f"{step},{step * DT:g},{u:.9g},{u / 2:.9g},0.58,1\n")


class CommonWindow(unittest.TestCase):
    def setUp(self):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        self.preset, self.ref = os.path.join(tmp.name, "preset"), os.path.join(tmp.name, "ref")

    def test_only_the_overlap_counts(self):
        case(self.preset, lambda t: 1.0 if t < 50 else 1.1, (0, 99.75))  # the last frame: cycle 99's phase 3
        case(self.ref, lambda t: 1.0, (50, 150))
        window, mine, theirs = common_window.compare(self.preset, self.ref, None)
        self.assertEqual(window, (50, 99.75))
        wiggle = 0.001 * sum(c % 3 for c in range(50, 100)) / 50  # cycles 50-99: 99 kept
        self.assertAlmostEqual(mine.v, 1.1 + wiggle, places=9)
        self.assertAlmostEqual(theirs.v, 1.0 + wiggle, places=9)

    def test_a_cycle_without_each_phase_once_does_not_count(self):
        case(self.preset, lambda t: 1.0, (0, 100), skip_cycle=60)
        self.assertEqual(len(common_window.cycle_means(self.preset, (0, 200))), 199)
        self.assertEqual(len(common_window.cycle_means(self.preset, (55, 64.75))), 9)

    def test_the_window_scatter_widens_and_a_foreign_one_leaves_a_lower_bound(self):
        case(self.preset, lambda t: 1.0, (0, 200))
        own = WindowScatter(0.05, 200.0, "own.json", theta=24.0)
        mean = common_window.window_mean(self.preset, (0, 100), own)
        self.assertGreaterEqual(mean.se, 0.05 * mean.v * (200 / 100) ** 0.5 - 1e-12)
        self.assertFalse(mean.lower_bound)
        other = WindowScatter(0.05, 200.0, "other.json", theta=19.0)
        self.assertTrue(common_window.window_mean(self.preset, (0, 100), other).lower_bound)

    def test_windows_apart_too_short_or_unreadable(self):
        case(self.preset, lambda t: 1.0, (0, 50))
        case(self.ref, lambda t: 1.0, (60, 150))
        with self.assertRaisesRegex(common_window.NoComparison, r"^no common window \(0-50 / 60-150 t0\)$"):
            common_window.compare(self.preset, self.ref, None)
        case(self.ref, lambda t: 1.0, (45, 150))
        with self.assertRaisesRegex(common_window.NoComparison, r"^45-50 t0: 5 whole cycles in .*, fewer than 10$"):
            common_window.compare(self.preset, self.ref, None)
        case(self.ref, lambda t: 1.0, (0, 150))
        with open(os.path.join(self.ref, "bulk_series.csv"), "w") as f:
            f.write("step,time,u_mean\n0,0,1\n")
        with self.assertRaisesRegex(ValueError, "bulk_series.csv: expected the columns step and u_surface, found "
                                                "step, time, u_mean"):
            common_window.compare(self.preset, self.ref, None)
        os.remove(os.path.join(self.ref, "bulk_series.csv"))
        with self.assertRaisesRegex(common_window.NoComparison, "^no bulk_series.csv in "):
            common_window.compare(self.preset, self.ref, None)
        with open(os.path.join(self.ref, "meta.json"), "w") as f:
            json.dump({"stage": "vibrate", "dt": DT}, f)
        with self.assertRaisesRegex(ValueError, "meta.json: expected vibration.period_steps, nphase and dt"):
            common_window.cycle_means(self.ref, (0, 10))


if __name__ == "__main__":
    unittest.main()
