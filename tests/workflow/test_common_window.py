"""vibrochute/common_window.py on fabricated bulk series: a preset's case and the
reference's are compared over the overlap of their sampled windows only, as cycle means
of whole dumped cycles: a preset 10 % faster after 50 t0 and sampled over 0-100 t0,
against a reference sampled over 50-150 t0, differs by 10 % over 50-100 t0 (by 5 % if its
whole window counted); a cycle with a phase frame missing does not count; windows that do
not overlap are said so."""
import json
import os
import tempfile
import unittest

from vibrochute import common_window

PERIOD_STEPS, NPHASE, DT = 1000, 4, 1e-3  # f = 1: one cycle per t0


def case(d, speed, window, skip_cycle=None):
    """A vibrated stage: its meta, profiles.json window (t0) and bulk series (speed(t) at
    each phase frame of every cycle from 0 to 200 t0; one frame of skip_cycle missing)."""
    os.makedirs(d)
    meta = {"stage": "vibrate", "params": {"theta": "24"}, "dt": DT,
            "vibration": {"period_steps": PERIOD_STEPS, "nphase": NPHASE, "dt": DT, "freq": 1.0}}
    with open(os.path.join(d, "meta.json"), "w") as f:
        json.dump(meta, f)
    with open(os.path.join(d, "profiles.json"), "w") as f:
        json.dump({"first_step": round(window[0] / DT), "last_step": round(window[1] / DT)}, f)
    with open(os.path.join(d, "bulk_series.csv"), "w") as f:
        f.write("# chutepost steady bulk series; settings: fabricated\nstep,time,u_surface,u_mean,bvf,ke\n")
        for c in range(200):
            for k in range(NPHASE):
                if c == skip_cycle and k == 1:
                    continue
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
        case(self.preset, lambda t: 1.0 if t < 50 else 1.1, (0, 100))
        case(self.ref, lambda t: 1.0, (50, 150))
        cell = common_window.compare(self.preset, self.ref, None)
        wiggle = 0.001 * sum(c % 3 for c in range(50, 100)) / 50  # cycles 50-99 end inside 100 t0
        self.assertTrue(cell.startswith(f"50-100 t0: {100 * ((1.1 + wiggle) / (1.0 + wiggle) - 1):+.2f} % ("), cell)
        self.assertNotIn(f"{100 * ((1.05 + wiggle) / (1.0 + wiggle) - 1):+.2f} %", cell)  # the whole window

    def test_a_cycle_missing_a_frame_does_not_count(self):
        case(self.preset, lambda t: 1.0, (0, 100), skip_cycle=60)
        means = dict(common_window.cycle_means(self.preset))
        self.assertNotIn(60.0, means)
        self.assertEqual(len(means), 199)
        self.assertAlmostEqual(means[61.0], 1.0 + 0.001 * (61 % 3), places=9)  # the wiggle averages out

    def test_windows_apart_or_too_short(self):
        case(self.preset, lambda t: 1.0, (0, 50))
        case(self.ref, lambda t: 1.0, (60, 150))
        self.assertEqual(common_window.compare(self.preset, self.ref, None), "no common window")
        with open(os.path.join(self.ref, "profiles.json"), "w") as f:
            json.dump({"first_step": 45000, "last_step": 150000}, f)
        self.assertEqual(common_window.compare(self.preset, self.ref, None),
                         f"45-50 t0: fewer than {common_window.MIN_CYCLES} cycles or no bulk series")


if __name__ == "__main__":
    unittest.main()
