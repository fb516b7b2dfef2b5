"""vibrochute/stagedir.check_identity: a stage folder asked for another value of an
identity parameter is refused; a parameter the stage was recorded without counts as the
one way there was then (vib_from: nv, the NV flow), so a case run before VIB_FROM
existed is not relabelled as started from a neighbour."""
import json
import os
import tempfile
import unittest

from vibrochute.params import BadParameter
from vibrochute.stagedir import check_identity


def recorded(tmp, params):
    with open(os.path.join(tmp, "meta.json"), "w") as f:
        json.dump({"stage": "vibrate", "params": params}, f)


class Identity(unittest.TestCase):
    def test_a_case_recorded_without_vib_from_started_from_the_nv_flow(self):
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "24", "freq": "0.1"})
            check_identity("vibrate", tmp, {"theta": "24", "freq": "0.1", "vib_from": "nv"})
            with self.assertRaisesRegex(BadParameter, "was run with vib_from=nv, now asked for vib_from=0.2"):
                check_identity("vibrate", tmp, {"theta": "24", "freq": "0.1", "vib_from": "0.2"})

    def test_another_value_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "24", "freq": "0.1", "vib_from": "0.2"})
            with self.assertRaisesRegex(BadParameter, "was run with freq=0.1, now asked for freq=0.2"):
                check_identity("vibrate", tmp, {"theta": "24", "freq": "0.2", "vib_from": "0.2"})


if __name__ == "__main__":
    unittest.main()
