"""Softened contacts keep the restitution: a head-on binary collision (decks/in.collision)
with the study's contacts and with contacts 30 times softer (stage.py's soften rule:
kn/s, gamma/sqrt(s), dt sqrt(s)) gives the same normal restitution, and both match the
linear spring-dashpot's exp(-gamma_n t_c / 2) = 0.883 to the time-discretisation error
of t_c/50 steps (measured: 0.8863 and 0.8812)."""
import math
import os
import subprocess
import unittest

import smokelib as S

from vibrochute import params
from vibrochute import stage  # the project's own parameter rules


def restitution(params):
    cmd = ["stdbuf", "-o0", "liggghts", "-in", os.path.join(S.REPO, "decks", "in.collision"),
           "-log", "none", "-var", "deckdir", os.path.join(S.REPO, "decks")]
    for k, v in params.items():
        cmd += ["-var", k, v]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    values = {l.split()[1]: float(l.split()[2]) for l in out.splitlines() if l.startswith("VC-RESULT")}
    return values["restitution"], values["expected"]


class Softening(unittest.TestCase):
    def test_scaling_rule(self):
        p = {"soften": "30", "kn": "2e5", "gamman": "50", "gammat": "25", "dt_max": "1e-4"}
        params.soften(p)
        self.assertAlmostEqual(float(p["kn"]), 2e5 / 30)
        self.assertAlmostEqual(float(p["gamman"]), 50 / math.sqrt(30))
        self.assertAlmostEqual(float(p["dt_max"]), 1e-4 * math.sqrt(30))
        # the contact time grows by sqrt(30): dt / t_c is unchanged
        ratio = params.contact_time(p) / params.contact_time({"kn": "2e5", "gamman": "50"})
        self.assertAlmostEqual(ratio, math.sqrt(30), places=9)

    def test_accuracy_presets(self):
        args = stage.parse_args(["flow", "--dir", "x", "--scene", "smoke", "--accuracy", "fast"])
        p = stage.collect_params(args)
        self.assertAlmostEqual(float(p["kn"]), 2e5 / 10)
        self.assertAlmostEqual(float(p["dt_max"]), 2.4e-4 * math.sqrt(10))
        params.validate("flow", p)  # dt below t_c/20 after the scaling
        # --var still wins over the preset
        args = stage.parse_args(["flow", "--dir", "x", "--scene", "smoke", "--accuracy", "balanced",
                                 "--var", "soften=3"])
        self.assertAlmostEqual(float(stage.collect_params(args)["kn"]), 2e5 / 3)
        # an unknown preset is refused with the known ones
        res = S.stage("flow", "--dir", "/tmp/vc-no-such", "--accuracy", "fastest")
        self.assertEqual(res.returncode, 2)
        self.assertIn("unknown accuracy preset 'fastest'", res.stderr)
        self.assertIn("balanced, fast, reference, stiff", res.stderr)
        # the pipeline keeps each preset's runs apart and passes the preset on
        out = subprocess.run(["make", "-n", "-C", S.REPO, "--no-print-directory", "run", "SCENE=smoke",
                              "ACCURACY=fast", "RUNS=/tmp/vc-presets"], capture_output=True, text=True).stdout
        self.assertIn("/tmp/vc-presets/smoke-particles-fast/base", out)
        self.assertIn("--accuracy fast", out)

    def test_restitution_is_kept(self):
        e_ref, expected = restitution({})
        soft = {"soften": "30", "kn": "2e5", "gamman": "50", "gammat": "25", "dt_max": "1e-4"}
        params.soften(soft)
        del soft["soften"]
        e_soft, expected_soft = restitution(soft)
        self.assertAlmostEqual(expected, math.exp(-0.5 * 50 * params.contact_time({})), places=12)
        self.assertAlmostEqual(expected_soft, expected, places=12)
        for e in (e_ref, e_soft):
            self.assertLess(abs(e - expected), 0.005 * expected)
        self.assertLess(abs(e_ref - e_soft), 0.01 * expected)


if __name__ == "__main__":
    unittest.main()
