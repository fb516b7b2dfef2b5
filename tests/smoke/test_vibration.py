"""Vibrated stage on the smoke scene: the base follows A sin(2 pi f t) at a low and a
high frequency in both modes; dumps fall exactly on the nphase phases of every period;
dt is adapted when no whole step count fits.

Mode particles (fix move wiggle) sets positions from the formula: exact to dump
precision. Mode mesh (fix move/mesh wiggle) advances the plane by v dt each step (its
velocity is exact), so its position is off A sin by up to one step of motion, A omega dt
(measured: 7.96e-5 d at f = 0.1, 7.96e-7 d at f = 10), periodic, no drift."""
import math
import os
import unittest

import smokelib as S


def run_case(mode, freq, cycles, nphase=8, vars_="atom_format=text atom_ext=txt"):
    S.make("simulate", mode=mode, extra=["THETA=24", f"FREQ={freq}", f"CYCLES={cycles}",
                                    f"NPHASE={nphase}", f"VARS={vars_}"])
    return os.path.join(S.scene_dir(mode), "theta24", f"f{freq}-G0.5-n{nphase}", "vibrate")


class BaseMotion(unittest.TestCase):
    def check_case(self, mode, freq, cycles, nphase=8, vars_="atom_format=text atom_ext=txt"):
        d = run_case(mode, freq, cycles, nphase, vars_)
        meta = S.load_meta(d)
        vib = meta["vibration"]
        self.assertAlmostEqual(vib["amplitude"], 0.5 / (2 * math.pi * freq) ** 2, places=15)
        # phase-locked: exactly nphase dumps per period, on the phases k / nphase
        steps = S.dump_steps(d)
        self.assertEqual(steps, [k * vib["phase_steps"] for k in range(nphase * cycles + 1)])
        for k, step in enumerate(steps):
            phase = (step * vib["dt"] * freq) % 1.0
            self.assertLess(min(abs(phase - (k % nphase) / nphase),
                                abs(phase - (k % nphase) / nphase - 1)), 1e-9)
        # base position: z0 + A sin(2 pi f t), to dump precision
        z0 = S.base_z(d, 0, meta)
        lag = self.mesh_lag(vib) if mode == "mesh" else 0.0
        for s in steps:
            z, precision = S.base_z_and_precision(d, s, meta)
            error = abs(z - z0 - S.expected_displacement(meta, s))
            self.assertLess(error, precision + lag, f"{mode} f={freq} step {s}: base off A sin by {error}")
        return d, meta, steps

    def test_particles_low_frequency(self):
        self.check_case("particles", 0.1, 1)

    def test_particles_high_frequency(self):
        self.check_case("particles", 10, 3)

    def test_particles_high_frequency_binary_dumps(self):
        self.check_case("particles", 10, 2, nphase=4, vars_="atom_format=bin atom_ext=bin")

    def test_mesh_low_frequency(self):
        d, meta, steps = self.check_case("mesh", 0.1, 1)
        self.check_stl(d, meta, steps)

    def test_mesh_high_frequency(self):
        d, meta, steps = self.check_case("mesh", 10, 3)
        self.check_stl(d, meta, steps)

    @staticmethod
    def mesh_lag(vib):
        """One step of the plane's motion at its fastest, A omega dt."""
        return vib["amplitude"] * 2 * math.pi * vib["freq"] * vib["dt"]

    def check_stl(self, d, meta, steps):
        """The STL dump of the plane keeps 6 significant digits only."""
        z_top, lag = meta["base_top"], self.mesh_lag(meta["vibration"])
        for s in steps:
            for z in S.read_stl_z(S.dump_path(d, s, "mesh")):
                self.assertLess(abs(z - z_top - S.expected_displacement(meta, s)), 1e-5 + lag)

    def test_period_not_a_whole_number_of_steps(self):
        # T = 1/0.3 is not a multiple of 8 * 1e-4: dt shrinks so that it is.
        d = run_case("particles", 0.3, 1)
        vib = S.load_meta(d)["vibration"]
        self.assertLessEqual(vib["dt"], 1e-4)
        self.assertAlmostEqual(vib["dt"] * vib["period_steps"], 1 / 0.3, places=12)
        self.assertEqual(vib["period_steps"] % 8, 0)
        self.assertEqual(S.dump_steps(d)[-1], vib["period_steps"])


if __name__ == "__main__":
    unittest.main()
