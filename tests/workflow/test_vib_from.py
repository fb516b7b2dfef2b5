"""Where a vibrated case starts (VIB_FROM, vib_from): params.neighbour_of reads nv, F and
F-nN and refuses anything else by name; check_case.py refuses a malformed VIB_FROM and a
VIB_FROM=F-nN whose case has not finished, with the command that makes it, before any
stage (make runs it first: workflow/mk/stages.mk case-check)."""
import os
import subprocess
import sys
import tempfile
import unittest

from vibrochute.params import BadParameter, neighbour_of

CHECK_CASE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                          "workflow", "check_case.py")


def check_case(*args):
    return subprocess.run([sys.executable, CHECK_CASE, *args], capture_output=True, text=True)


class NeighbourOf(unittest.TestCase):
    def test_the_forms_make_passes(self):
        self.assertIsNone(neighbour_of("nv"))
        self.assertIsNone(neighbour_of(None))
        self.assertEqual(neighbour_of("0.2"), ("0.2", None))
        self.assertEqual(neighbour_of("10"), ("10", None))
        self.assertEqual(neighbour_of("0.1-n8"), ("0.1", "8"))
        self.assertEqual(neighbour_of("1e-1-n40"), ("1e-1", "40"))

    def test_typos_are_refused_by_name(self):
        for bad in ("0.1n8", "0.1-8", "0.1-n0", "0.1-n", "-n8", "f0.1", "0.1 -n8"):
            with self.assertRaisesRegex(BadParameter, f"VIB_FROM.*{bad!r}: expected nv, a frequency F, or F-nN",
                                        msg=bad):
                neighbour_of(bad)


class CheckCase(unittest.TestCase):
    def test_a_malformed_vib_from_is_refused_before_any_stage(self):
        res = check_case("--vib-from", "0.1n8")
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("'0.1n8': expected nv, a frequency F, or F-nN", res.stderr)
        self.assertIn("nothing was run", res.stderr)

    def test_a_neighbour_at_another_nphase_must_have_finished(self):
        with tempfile.TemporaryDirectory() as tmp:
            case = os.path.join(tmp, "theta19", "f0.1-G0.5-n8", "vibrate")
            stamp = os.path.join(case, "done.cauto")
            res = check_case("--vib-from", "0.1-n8", "--neighbour", f"19={stamp}")
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn(f"VIB_FROM=0.1-n8: no finished case {case} (no done.cauto)", res.stderr)
            self.assertIn("make run THETA=19 FREQ=0.1 NPHASE=8 CYCLES=auto GAMMA=0.5", res.stderr)
            os.makedirs(case)
            open(stamp, "w").close()
            res = check_case("--vib-from", "0.1-n8", "--neighbour", f"19={stamp}")
            self.assertEqual(res.returncode, 0, res.stderr)


if __name__ == "__main__":
    unittest.main()
