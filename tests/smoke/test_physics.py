"""Physics of chutepost's profiles on LIGGGHTS runs of the project's decks (SPEC.md 4):
a static bed carries its weight (method of planes to solver precision, contacts within
the contact-dump error) and its stress ratio is tan(theta) at every depth."""
import math
import os
import unittest

import smokelib as S


def stage(theta):
    return os.path.join(S.scene_dir(), f"theta{theta}", "flow")


def interior(rows, W):
    """Bins clear of the base contacts (k >= 1) and of the free surface (weight above
    > 10 % of the bottom's)."""
    return [k for k in range(1, len(rows)) if W[k] > 0.1 * W[0]]


class StaticBed(unittest.TestCase):
    """theta = 10: a bed far from its angle of repose, relaxed for 20 t0 (KE per
    particle ~1e-8 m g d): its traction equals its weight."""

    @classmethod
    def setUpClass(cls):
        cls.d = stage(10)
        cls.meta = S.load_meta(cls.d)
        cls.rows = S.profiles(cls.d)
        cls.W = S.weight_above(cls.d, cls.rows, cls.meta)

    def test_method_of_planes_equals_weight_above(self):
        # measured 1.2e-4 of the bottom weight: the bed's residual motion, not the method
        for k, row in enumerate(self.rows):
            self.assertLess(abs(row["mop_zz"] - self.W[k]), 5e-4 * self.W[0], f"bin {k}")

    def test_contact_stress_equals_weight_above(self):
        for k in interior(self.rows, self.W):
            self.assertLess(abs(self.rows[k]["sc_zz"] - self.W[k]), 1e-3 * self.W[k], f"bin {k}")
            self.assertLess(abs(self.rows[k]["dmop_zz"]), 1e-3 * self.W[k], f"bin {k}")

    def test_stress_ratio_is_tan_theta(self):
        tan = math.tan(math.radians(10))
        for k in interior(self.rows, self.W):
            self.assertLess(abs(self.rows[k]["mu_zz"] - tan), 1e-3, f"bin {k}")
            self.assertLess(abs(-self.rows[k]["mop_zx"] / self.rows[k]["mop_zz"] - tan), 1e-3)

    def test_continuum_weight_from_volume_fraction(self):
        """sigma_zz(z) = rho_p g cos(theta) * integral_z^top phi dz' (SPEC.md 4); the bin
        average of the integral uses the exact-volume phi of the bins above, plus half
        the bin itself."""
        rho_p, cos_t = self.meta["density"], math.cos(math.radians(10))
        for k in interior(self.rows, self.W):
            above = sum(r["phi"] for r in self.rows[k + 1:]) + 0.5 * self.rows[k]["phi"]
            expected = rho_p * cos_t * above
            # phi varies inside a bin: a few per cent, not more
            self.assertLess(abs(self.rows[k]["s_zz"] - expected), 0.03 * expected, f"bin {k}")

    def test_volume_is_conserved_by_binning(self):
        area = self.meta["box"]["Lx"] * self.meta["box"]["Ly"]
        n_flow = self.meta["scene_info"]["n_flow"]
        total = sum(r["phi"] for r in self.rows) * area
        below = 0.0
        import json
        with open(os.path.join(self.d, "profiles.json")) as fh:
            below = json.load(fh)["volume_fraction_below_zmin"]
        self.assertAlmostEqual(total / (1 - below), n_flow * math.pi / 6, delta=1e-9 * n_flow)


class TiltedStaticBed(unittest.TestCase):
    """theta = 19, the angle of repose: static, but creeping; the ratio holds within
    sampling error."""

    def test_stress_ratio_is_tan_theta_within_sampling_error(self):
        d = stage(19)
        rows = S.profiles(d)
        W = S.weight_above(d, rows, S.load_meta(d))
        tan = math.tan(math.radians(19))
        for k in interior(rows, W):
            err = 3 * rows[k]["mu_zz_se"] + 2e-3  # + the contact dumps' recompute error
            self.assertLess(abs(rows[k]["mu_zz"] - tan), err, f"bin {k}: {rows[k]['mu_zz']}")
        for k, row in enumerate(rows):  # the traction carries the weight (ringing bed: 1 %)
            self.assertLess(abs(row["mop_zz"] - W[k]), 0.02 * W[0], f"bin {k}")


if __name__ == "__main__":
    unittest.main()
