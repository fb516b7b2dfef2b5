"""chutepost's default master-curve constants are the ones `make master-curve` measured
(docs/measured/master-curve.json, read by the build): the built program's flowcurve.json
reports exactly those numbers, and names that file as their source."""
import json
import os
import subprocess
import tempfile
import unittest

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
MEASURED = os.path.join(REPO, "docs", "measured", "master-curve.json")
PROFILES = os.path.join(REPO, "docs", "measured", "paper-24-nv-3000", "profiles.csv")
CHUTEPOST = os.environ.get("VC_CHUTEPOST", os.path.join(REPO, "build", "postproc", "chutepost"))


class MasterDefaults(unittest.TestCase):
    def test_defaults_are_the_measured_constants(self):
        with open(MEASURED) as fh:
            measured = json.load(fh)["constants"]
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "flowcurve.csv")
            subprocess.run([CHUTEPOST, "flowcurve", PROFILES, "-o", out],
                           check=True, capture_output=True)
            with open(os.path.join(tmp, "flowcurve.json")) as fh:
                master = json.load(fh)["master"]
        for ours, theirs in (("phi_c", "phi_c"), ("a_qs", "a_QS"), ("a_int", "a_int"), ("b", "b")):
            self.assertEqual(master[theirs], measured[ours], ours)
        self.assertIn("docs/measured/master-curve.json", master["constants_source"])


if __name__ == "__main__":
    unittest.main()
