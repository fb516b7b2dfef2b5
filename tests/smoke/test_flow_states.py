"""NV flow stage on the smoke scene: particle count, no lost atoms, 19 degrees static,
24 degrees accelerating (numbers read from the dumps and logs)."""
import os
import unittest

import smokelib as S


def flow_dir(theta, mode="particles"):
    return os.path.join(S.scene_dir(mode), f"theta{theta}", "flow")


class FlowStates(unittest.TestCase):
    def frames(self, theta):
        d = flow_dir(theta)
        meta = S.load_meta(d)
        return meta, [S.read_atoms(S.dump_path(d, s), meta["atom_columns"])[1]
                      for s in S.dump_steps(d)]

    def test_particle_count_and_no_loss(self):
        n_flow = int(S.load_meta(os.path.join(S.scene_dir(), "bed"))["derived"]["n_flow"])
        self.assertEqual(n_flow, 300)  # the smoke scene asks for 300
        for theta in (19, 24):
            meta, frames = self.frames(theta)
            self.assertGreater(len(frames), 5)
            for cols in frames:
                self.assertEqual(sum(1 for t in cols["type"] if t == meta["flow_type"]), n_flow)
            rows = S.thermo_rows(os.path.join(flow_dir(theta), "log.lammps"))
            self.assertEqual({r[5] for r in rows}, {float(len(frames[0]["id"]))})

    def test_dump_columns_are_what_the_deck_printed(self):
        """meta.json's columns and keywords come from the decks' VC-META lines: the text
        dump's own header and the deck's compute line say the same."""
        d = flow_dir(24)
        meta = S.load_meta(d)
        with open(S.dump_path(d, S.dump_steps(d)[0])) as fh:
            header = next(line for line in fh if line.startswith("ITEM: ATOMS"))
        self.assertEqual(header.split()[2:], meta["atom_columns"])
        with open(os.path.join(S.REPO, "decks", "lib", "monitor.lig")) as fh:
            line = next(l for l in fh if l.startswith("variable") and "contact_keywords" in l)
        self.assertEqual(line.split('"')[1].split(), meta["contact_keywords"])
        self.assertEqual(len(meta["contact_keywords"]), 7)
        self.assertNotIn("atom_columns", meta["derived"])

    def test_19_degrees_stays_static(self):
        meta, frames = self.frames(19)
        for cols in frames:
            vx = [v for v, t in zip(cols["vx"], cols["type"]) if t == meta["flow_type"]]
            self.assertLess(abs(S.mean(vx)), 1e-3)  # sqrt(g d); a flowing bed has ~0.3
        rows = S.thermo_rows(os.path.join(flow_dir(19), "log.lammps"))
        self.assertLess(rows[-1][2], 1e-5)  # KE per particle, m g d

    def test_24_degrees_accelerates(self):
        rows = S.thermo_rows(os.path.join(flow_dir(24), "log.lammps"))
        t_end = rows[-1][1]
        early = [r[3] for r in rows if 0.5 < r[1] < 1.5]
        late = [r[3] for r in rows if r[1] > t_end - 2]
        self.assertGreater(S.mean(late), S.mean(early) + 0.1)
        self.assertGreater(S.mean(late), 0.1)


if __name__ == "__main__":
    unittest.main()
