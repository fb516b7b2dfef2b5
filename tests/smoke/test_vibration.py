"""Vibrated stage on the smoke scene: the base follows A sin(2 pi f t) at a low and a
high frequency in both modes; dumps fall exactly on the nphase phases of every period;
dt is adapted when no whole step count fits.

Both modes drive the base from the vibrate stage's own step count (decks/lib/vibrate_*.lig):
mode particles sets positions from the formula, mode mesh moves the plane by exactly the
sine's increment each step; both are on A sin(2 pi f t) to round-off.

PhaseOrigin chooses flows that would expose a clock counted from the flow stage's last
step: f = 0.125 after a 20 t0 flow (2.5 periods: the sine's sign flips) and the balanced
preset at f = 0.2 (the flow's and the vibration's time steps differ: a fraction of a
period, and a jump at the first step)."""
import math
import os
import subprocess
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
        # as the deck printed it (VC-META, 15 significant digits)
        want = 0.5 / (2 * math.pi * freq) ** 2
        self.assertAlmostEqual(vib["amplitude"], want, delta=1e-14 * want)
        # phase-locked: exactly nphase dumps per period, on the phases k / nphase
        steps = S.dump_steps(d)
        self.assertEqual(steps, [k * vib["phase_steps"] for k in range(nphase * cycles + 1)])
        for k, step in enumerate(steps):
            phase = (step * vib["dt"] * freq) % 1.0
            self.assertLess(min(abs(phase - (k % nphase) / nphase),
                                abs(phase - (k % nphase) / nphase - 1)), 1e-9)
        # base position: z0 + A sin(2 pi f t), to dump precision
        z0 = S.base_z(d, 0, meta)
        for s in steps:
            z, precision = S.base_z_and_precision(d, s, meta)
            error = abs(z - z0 - S.expected_displacement(meta, s))
            self.assertLess(error, precision, f"{mode} f={freq} step {s}: base off A sin by {error}")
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

    def check_stl(self, d, meta, steps):
        """The STL dump of the plane keeps 6 significant digits only."""
        z_top = meta["base_top"]
        for s in steps:
            for z in S.read_stl_z(S.dump_path(d, s, "mesh")):
                self.assertLess(abs(z - z_top - S.expected_displacement(meta, s)), 1e-5)

    def test_period_not_a_whole_number_of_steps(self):
        # T = 1/0.3 is not a multiple of 8 * 1e-4: dt shrinks so that it is.
        d = run_case("particles", 0.3, 1)
        vib = S.load_meta(d)["vibration"]
        self.assertLessEqual(vib["dt"], 1e-4)
        self.assertAlmostEqual(vib["dt"] * vib["period_steps"], 1 / 0.3, places=12)
        self.assertEqual(vib["period_steps"] % 8, 0)
        self.assertEqual(S.dump_steps(d)[-1], vib["period_steps"])


def base_heights(stage_dir, step, meta):
    """{id: z} of the base spheres in one dumped frame."""
    _, cols = S.read_atoms(S.dump_path(stage_dir, step), meta["atom_columns"])
    return {i: z for i, z, t in zip(cols["id"], cols["z"], cols["type"]) if t == meta["base_type"]}


class PhaseOrigin(unittest.TestCase):
    def check_on_sine(self, extra, theta, freq, cycles):
        S.make("simulate", extra=[f"THETA={theta}", f"FREQ={freq}", f"CYCLES={cycles}", *extra])
        scene = S.scene_dir() + "".join(f"-{e.split('=')[1]}" for e in extra if e.startswith("ACCURACY="))
        flow = os.path.join(scene, f"theta{theta}", "flow")
        d = os.path.join(scene, f"theta{theta}", f"f{freq}-G0.5-n8", "vibrate")
        meta, vib = S.load_meta(d), S.load_meta(d)["vibration"]
        # the rest heights: the base in the flow stage's last frame (an independent record)
        rest = base_heights(flow, S.dump_steps(flow)[-1], S.load_meta(flow))
        self.assertLess(abs(vib["base_check"]["error_d"]), 1e-9)
        for step in S.dump_steps(d):
            want = vib["amplitude"] * math.sin(2 * math.pi * freq * step * vib["dt"])
            got = base_heights(d, step, meta)
            worst = max(abs(z - rest[i] - want) for i, z in got.items())
            self.assertLess(worst, 1e-9, f"f={freq} step {step}: base off z_rest + A sin by {worst:.3g} d")
        return d, flow, meta

    def check_profiles_agree(self, d):
        """Depth origin from the base atoms' mean height and from A sin: the same profiles."""
        analytic = S.profiles(d, "--base-motion", "analytic", out=os.path.join(d, "p-analytic.csv"))
        atoms = S.profiles(d, "--base-motion", "atoms", out=os.path.join(d, "p-atoms.csv"))
        self.assertEqual(len(analytic), len(atoms))
        for a, b in zip(analytic, atoms):
            for key in a:
                if math.isnan(a[key]):
                    self.assertTrue(math.isnan(b[key]), f"{key} at phase {a['phase']} z {a['z_mid']}")
                    continue
                self.assertAlmostEqual(a[key], b[key], delta=1e-9 * (1 + abs(a[key])),
                                       msg=f"{key} at phase {a['phase']} z {a['z_mid']}")

    def test_period_not_dividing_the_flow_length(self):
        # 20 t0 of flow are 2.5 periods of f = 0.125: a clock started at the flow's end
        # would run the base at -A sin.
        d, _, _ = self.check_on_sine([], 19, 0.125, 1)
        self.check_profiles_agree(d)

    def test_preset_with_another_time_step(self):
        # balanced: flow dt 3.162e-4, vibrate dt 3.161e-4 at f = 0.2 (5 t0 = 15816 steps)
        d, _, _ = self.check_on_sine(["ACCURACY=balanced"], 24, 0.2, 1)
        self.check_profiles_agree(d)


class NeighbourStart(unittest.TestCase):
    """VIB_FROM=4: the f = 5 case starts from the f = 4 case's final state (a whole number
    of f = 4 cycles, so its base is back at rest), and its base follows its own sine from
    its own step 0; the start is part of its identity."""

    def test_a_case_from_the_neighbouring_frequency(self):
        S.make("simulate", extra=["THETA=24", "FREQ=5", "CYCLES=2", "VIB_FROM=4"])
        scene = os.path.join(S.scene_dir(), "theta24")
        first, d = (os.path.join(scene, f"f{f}-G0.5-n8", "vibrate") for f in (4, 5))
        meta, vib = S.load_meta(d), S.load_meta(d)["vibration"]
        self.assertEqual(meta["upstream"], first)
        self.assertEqual(meta["params"]["vib_from"], "4")
        self.assertEqual(S.load_meta(first)["params"]["vib_from"], "nv")
        # rest heights: the base in the f = 4 case's last frame, two whole cycles in
        rest = base_heights(first, S.dump_steps(first)[-1], S.load_meta(first))
        self.assertLess(abs(vib["base_check"]["error_d"]), 1e-9)
        for step in S.dump_steps(d):
            want = vib["amplitude"] * math.sin(2 * math.pi * 5 * step * vib["dt"])
            worst = max(abs(z - rest[i] - want) for i, z in base_heights(d, step, meta).items())
            self.assertLess(worst, 1e-9, f"step {step}: base off z_rest + A sin by {worst:.3g} d")
        # the same folder asked to start from the NV flow: refused, nothing changed
        res = S.stage("vibrate", "--dir", d, "--upstream", os.path.join(scene, "flow"), "--var", "theta=24",
                      "--var", "freq=5", "--var", "cycles=3", "--var", "vib_from=nv", *S.TEXT_DUMPS)
        self.assertEqual(res.returncode, 2, res.stderr)
        self.assertIn("was run with vib_from=4, now asked for vib_from=nv", res.stderr)

    def test_the_same_case_at_another_phase_resolution(self):
        """NPHASE=4 VIB_FROM=4-n8: the f = 4 case binned in 4 phases continues the 8-phase
        case's final state (as NPHASE=40 VIB_FROM=0.1-n8 does at paper scale), its base on
        its own sine from its own step 0; a VIB_FROM case not yet run is refused by name."""
        S.make("simulate", extra=["THETA=24", "FREQ=4", "CYCLES=2"])
        S.make("simulate", extra=["THETA=24", "FREQ=4", "CYCLES=2", "NPHASE=4", "VIB_FROM=4-n8"])
        scene = os.path.join(S.scene_dir(), "theta24")
        first, d = (os.path.join(scene, f"f4-G0.5-n{n}", "vibrate") for n in (8, 4))
        meta, vib = S.load_meta(d), S.load_meta(d)["vibration"]
        self.assertEqual(meta["upstream"], first)
        self.assertEqual(meta["params"]["vib_from"], "4-n8")
        self.assertEqual(meta["params"]["nphase"], "4")
        rest = base_heights(first, S.dump_steps(first)[-1], S.load_meta(first))
        for step in S.dump_steps(d):
            want = vib["amplitude"] * math.sin(2 * math.pi * 4 * step * vib["dt"])
            worst = max(abs(z - rest[i] - want) for i, z in base_heights(d, step, meta).items())
            self.assertLess(worst, 1e-9, f"step {step}: base off z_rest + A sin by {worst:.3g} d")
        # refused by case-check, before any stage: the f = 5 case's folder is not made
        res = subprocess.run(["make", "-C", S.REPO, "--no-print-directory", f"RUNS={S.RUNS}", "SCENE=smoke",
                              "NP=1", "THETA=24", "FREQ=5", "CYCLES=2", "NPHASE=4", "VIB_FROM=3-n2", "simulate"],
                             capture_output=True, text=True)
        self.assertNotEqual(res.returncode, 0)
        self.assertIn(f"VIB_FROM=3-n2: no finished case {os.path.join(scene, 'f3-G0.5-n2', 'vibrate')}", res.stderr)
        self.assertIn("make run THETA=24 FREQ=3 NPHASE=2 CYCLES=2", res.stderr)
        self.assertFalse(os.path.exists(os.path.join(scene, "f5-G0.5-n4")))


if __name__ == "__main__":
    unittest.main()
