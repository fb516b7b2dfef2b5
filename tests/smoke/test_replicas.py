"""make replicas: a second seed gives an independent packing in its own folder (same
particle count, other positions), its own campaign, and the findings of both replicas
side by side."""
import os
import unittest

import smokelib as S

SEEDS = ("15485863", "67867967")
# On the smoke cross-section (6 x 4 d) loose insertion at the default 0.25 is near the
# random-insertion limit and this seed cannot place all 300 spheres (the bed stage stops
# and says so): the replica inserts at 0.2. The default seed's bed exists already.
ARGS = ["THETAS=24", "FREQS=10", "CYCLES=3", f"SEEDS={' '.join(SEEDS)}",
        "VARS=atom_format=text atom_ext=txt ins_fraction=0.2"]


class Replicas(unittest.TestCase):
    def test_two_replicas(self):
        S.make("replicas", extra=ARGS)
        first, second = S.scene_dir(), S.scene_dir() + "-seed" + SEEDS[1]
        meta_a, meta_b = (S.load_meta(os.path.join(d, "bed")) for d in (first, second))
        self.assertEqual(meta_a["scene_info"]["n_flow"], meta_b["scene_info"]["n_flow"])
        self.assertEqual(meta_b["params"]["seed"], SEEDS[1])
        # another packing: the settled bed top differs
        self.assertNotEqual(meta_a["scene_info"]["bed_top"], meta_b["scene_info"]["bed_top"])
        for d in (first, second):
            self.assertTrue(os.path.exists(os.path.join(d, "findings.md")), d)
            self.assertTrue(os.path.exists(os.path.join(d, "theta24", "f10-G0.5-n8", "vibrate", "plots",
                                                        "flowcurve.png")), d)
        with open(S.scene_dir() + "-replicas.md") as f:
            text = f.read()
        self.assertIn("smoke-particles-seed" + SEEDS[1], text)
        self.assertIn("NV: Bagnold profile", text)
        # every row's count is the number of its replicas whose verdict is "consistent"
        # (an "undecided" or "not consistent" one does not count)
        rows = [l for l in text.splitlines() if l.startswith("| 24 |")]
        self.assertGreater(len(rows), 3)
        for row in rows:
            cells = [c.strip() for c in row.strip().strip("|").split(" | ")]
            replicas, count = cells[2:-1], cells[-1]
            self.assertEqual(len(replicas), 2, row)
            held = sum(c.startswith("consistent:") for c in replicas)
            self.assertEqual(count, f"{held} of 2", row)


if __name__ == "__main__":
    unittest.main()
