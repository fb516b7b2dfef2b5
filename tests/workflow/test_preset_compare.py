"""vibrochute/preset_compare.py on fabricated campaigns: a preset's vibrated case is
compared with the reference's over the whole cycle (cycle means of u_surface, u_mean and
BVF, profile differences over every phase and depth bin), not at phase 0 alone: a fast
case equal to the reference at phase 0 and 10 % faster at the other seven phases differs
by 7/8 x 10 % = 8.75 % in its means and by sqrt(7/8) x 10 % = 9.35 % rms in u_x. And a
preset that loses the dilation differs although its BVF is within 3 % of the reference's:
the vibration effects are held to 3 % of the reference's effect."""
import argparse
import csv
import json
import os
import shutil
import tempfile
import unittest

from vibrochute import preset_compare

NPHASE, BINS = 8, 12
LOG = "Loop time of 36.0 on 1 procs for 1000 steps with 2000 atoms\n"


def write_csv(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def stage(d, nphase, speed, bvf=0.567, bvf_plateau=None):
    """A finished, post-processed stage whose velocities at phase bin k are speed(k) and
    whose BVF is bvf at every phase (its BVF_plateau column bvf_plateau, none when None)."""
    os.makedirs(d)
    vibrated = nphase > 1
    meta = {"stage": "vibrate" if vibrated else "flow", "status": "done", "final_step": 2000000, "dt": 1e-4,
            "base_top": 4.0, "params": {"dt_max": "1e-4", "freq": "10", "nphase": str(nphase)},
            "derived": {"kn": 2e5, "diameter": 1.0, "particle_mass": 1.0}}
    if vibrated:
        meta["vibration"] = {"period_steps": 1000}
    with open(os.path.join(d, "meta.json"), "w") as fh:
        json.dump(meta, fh)
    for name, text in (("done", ""), ("log.lammps", LOG)):
        with open(os.path.join(d, name), "w") as fh:
            fh.write(text)
    with open(os.path.join(d, "steady.json" if vibrated else "flow-check.json"), "w") as fh:
        json.dump({"steady": True, "from_first_time": 0.0, "window": [0, 200], "thermo": {}}, fh)
    with open(os.path.join(d, "profiles.json"), "w") as fh:
        json.dump({"first_step": 0, "last_step": 2000000}, fh)
    phases = [k / nphase for k in range(nphase)]
    plateau = {} if bvf_plateau is None else {"BVF_plateau": bvf_plateau}
    write_csv(os.path.join(d, "bulk.csv"), [
        {"phase_bin": k, "phase": p, "BNS": 40.0, "BNS_se": 0.5, "BVF": bvf, "BVF_se": 1e-4, "surface": BINS,
         "u_surface": 4.0 * speed(k), "u_surface_se": 0.01, **plateau} for k, p in enumerate(phases)])
    write_csv(os.path.join(d, "profiles.csv"), [
        {"phase_bin": k, "phase": p, "z_lo": j, "z_mid": j + 0.5, "z_hi": j + 1, "phi": 0.57, "rho": 0.6,
         "ux": (j + 1) * 0.25 * speed(k), "ux_se": 0.002, "s_zz": 20.0 - j, "s_zz_se": 0.1}
        for k, p in enumerate(phases) for j in range(BINS + 1)])


class PresetCompare(unittest.TestCase):
    def setUp(self):
        self.runs = tempfile.mkdtemp(prefix="vc-presets-")
        self.addCleanup(shutil.rmtree, self.runs, True)
        for preset, faster in (("", 1.0), ("-fast", 1.1)):
            root = os.path.join(self.runs, f"paper-particles{preset}", "theta24")
            stage(os.path.join(root, "flow"), 1, lambda k: 1.0)
            stage(os.path.join(root, f"f10-G0.5-n{NPHASE}", "vibrate"), NPHASE,
                  lambda k, x=faster: 1.0 if k == 0 else x)
        self.a = argparse.Namespace(runs=self.runs, scene="paper", mode="particles", presets="fast",
                                    cases="24:0 24:10", gamma="0.5", nphase=str(NPHASE), window_scatter="none")

    def row(self, label):
        line = next(l for l in preset_compare.table(self.a) if l.startswith(f"| fast | {label} |"))
        return [c.strip() for c in line.split("|")[1:-1]]

    def test_a_vibrated_case_is_compared_over_the_cycle(self):
        r = self.row("24 deg, f = 10")
        self.assertTrue(r[2].startswith("+8.75 %"), r)   # u_surface, cycle mean
        self.assertTrue(r[3].startswith("+8.75 %"), r)   # u_mean, cycle mean
        self.assertTrue(r[4].startswith("+0.00 %"), r)   # BVF
        self.assertTrue(r[5].startswith("+8.75 +/-"), r)  # u_surface effect over its NV control
        self.assertTrue(r[7].startswith("9.35 %"), r)    # u_x, rms over phases and depths
        self.assertTrue(r[8].startswith("0.00 %"), r)    # sigma_zz
        self.assertIn("differs: u_surface, u_mean, u_surface effect", r[13])

    def test_an_nv_flow_has_its_one_bin(self):
        r = self.row("24 deg, NV")
        self.assertTrue(r[2].startswith("+0.00 % (+0.0 SE)"), r)
        self.assertEqual(r[13], "agrees")

    def test_a_preset_that_loses_the_dilation_differs(self):
        # the reference's bed dilates by 0.012 under vibration, the preset's by 0.002: its
        # BVF is 1.8 % above the reference's (within 3 %), its dilation a sixth of it
        for preset, bvf in (("", 0.555), ("-fast", 0.565)):
            d = os.path.join(self.runs, f"paper-particles{preset}", "theta24", f"f10-G0.5-n{NPHASE}", "vibrate")
            shutil.rmtree(d)
            stage(d, NPHASE, lambda k: 1.0, bvf)
        r = self.row("24 deg, f = 10")
        self.assertTrue(r[4].startswith("+1.80 %"), r)
        self.assertEqual(r[6], "-0.0020 +/- 0.0001 / -0.0120 +/- 0.0001", r)
        self.assertEqual(r[13].split(" (")[0], "differs: BVF change", r)


    def test_a_lower_bound_se_is_marked(self):
        # the reference's vibrated BVF: no blocking plateau (its SE a lower bound), so the
        # BVF difference's count of SEs is an upper bound and the BVF change's SE is >=
        d = os.path.join(self.runs, "paper-particles", "theta24", f"f10-G0.5-n{NPHASE}", "vibrate")
        shutil.rmtree(d)
        stage(d, NPHASE, lambda k: 1.0, 0.555, bvf_plateau=0)
        r = self.row("24 deg, f = 10")
        self.assertRegex(r[4], r"^\+[0-9.]+ % \(at most [0-9.]+ SE\)$")
        self.assertRegex(r[6], r"^[-+0-9.]+ \+/- [0-9.]+ / [-+0-9.]+ \+/- >=[0-9.]+$")
        self.assertNotIn("at most", r[2])  # u_surface's SE is the blocks' own
        self.assertNotIn(">=", self.row("24 deg, NV")[2])


if __name__ == "__main__":
    unittest.main()
