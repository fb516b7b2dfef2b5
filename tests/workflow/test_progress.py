"""The progress line of workflow/stage.py: the rate and the time left follow the last
few minutes, not the average since the start (a run slowed by a shared machine)."""
import io
import unittest

from vibrochute.liggghts import Progress


class Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def run(progress, clock, steps_per_s, seconds, step):
    """Feed one thermo line per 10 s at the given rate; returns the step reached."""
    for _ in range(int(seconds / 10)):
        clock.now += 10
        step += int(steps_per_s * 10)
        progress.update(step, step * 1e-4, "")
    return step


class RateWindow(unittest.TestCase):
    def test_rate_follows_the_last_minutes(self):
        clock, out = Clock(), io.StringIO()
        p = Progress("flow", clock=clock, out=out)
        p.total = 20_000_000
        p.update(0, 0.0, "")
        step = run(p, clock, 400, 3600, 0)        # an hour at 400 steps/s (shared machine)
        step = run(p, clock, 1000, 600, step)     # then ten minutes at 1000
        last = out.getvalue().strip().splitlines()[-1]
        self.assertIn(" 1000 steps/s", last)     # the average since the start would be 486
        printed = int(last.split(" step ")[1].split("/")[0])
        self.assertGreater(printed, step - 1000 * 70)  # a line at least every minute
        left = (20_000_000 - printed) / 1000
        self.assertIn(f"left {int(left // 3600)}h{int(left % 3600 // 60):02d}m", last)

    def test_a_new_step_count_restarts_the_rate(self):
        clock, out = Clock(), io.StringIO()
        p = Progress("vibrate", clock=clock, out=out)
        p.update(5000, 0.5, "")
        run(p, clock, 800, 120, 5000)
        p.update(0, 0.0, "")                       # reset_timestep
        run(p, clock, 200, 70, 0)
        self.assertIn(" 200 steps/s", out.getvalue().strip().splitlines()[-1])


if __name__ == "__main__":
    unittest.main()
