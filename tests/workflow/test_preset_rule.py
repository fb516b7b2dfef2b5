"""vibrochute/preset_rule.py: a softened preset is valid for a vibrated case when sound
crosses the reference's bed, with the preset's contacts, within a tenth of the period.
On a paper-like bed (surface 45 d above the base's top, the depth bulk.csv gives; its
base_top of 4 d is the base's height above the floor, not to be subtracted; kn = 2e5, m = 1)
at kn / 10: t_sound = 45 / sqrt(2e4) = 0.318 t0, so valid at f = 0.1 and 0.2 (0.032,
0.064), not at f = 1 (0.318) or 10; the reference's contacts are valid at any f; a case
that has run is judged by the contacts it ran with; an NV flow has no period to judge by."""
import unittest

from vibrochute import preset_rule

BED = {"surface": 45.0, "meta": {"base_top": 4.0, "derived": {"kn": 2e5, "diameter": 1.0, "particle_mass": 1.0}}}


class PresetRule(unittest.TestCase):
    def test_softened_contacts_at_the_study_frequencies(self):
        for freq, expected in (("0.1", True), ("0.2", True), ("1", False), ("10", False)):
            ok, ratio = preset_rule.valid("fast", BED, freq)
            self.assertEqual(ok, expected, freq)
            self.assertAlmostEqual(ratio, 45 / 2e4 ** 0.5 * float(freq), places=12)

    def test_the_boundary_is_a_tenth_of_the_period(self):
        # f with t_sound / T exactly 0.1, and 1 % above it
        f = 0.1 / (45 / 2e4 ** 0.5)
        self.assertTrue(preset_rule.valid("balanced", BED, f)[0])
        self.assertFalse(preset_rule.valid("balanced", BED, 1.01 * f)[0])

    def test_the_reference_contacts_and_nv_flows(self):
        self.assertTrue(preset_rule.valid("reference", BED, "10")[0])
        # the stiff preset keeps the study's contacts (only its time step is longer)
        self.assertTrue(preset_rule.valid("stiff", BED, "10")[0])
        self.assertEqual(preset_rule.valid("fast", BED, "0"), (None, None))

    def test_a_case_that_ran_is_judged_by_its_own_contacts(self):
        # a "fast" case that ran with the reference's kn (VARS=soften=1, say) is valid at
        # f = 10; one at kn / 3 is judged at kn / 3: 45 / sqrt(2e5 / 3) x 0.5 = 0.087
        self.assertTrue(preset_rule.valid("fast", BED, "10", case=BED)[0])
        third = {"meta": {"derived": {"kn": 2e5 / 3}}}
        ok, ratio = preset_rule.valid("fast", BED, "0.5", case=third)
        self.assertTrue(ok)
        self.assertAlmostEqual(ratio, 45 / (2e5 / 3) ** 0.5 * 0.5, places=12)

    def test_an_unknown_preset_is_named(self):
        with self.assertRaisesRegex(Exception, "unknown accuracy preset 'quick'"):
            preset_rule.valid("quick", BED, "1")


if __name__ == "__main__":
    unittest.main()
