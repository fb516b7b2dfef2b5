"""vibrochute/stagedir.check_identity: a stage folder asked for another value of an
identity parameter is refused; a parameter the stage was recorded without counts as the
one way there was then (vib_from: nv, the NV flow), so a case run before VIB_FROM
existed is not relabelled as started from a neighbour. A flow warm-started from a profile
file is the same start when the file asked for now holds the same bytes (a copy of the
scene's default elsewhere), another start when it differs by one byte."""
import json
import os
import tempfile
import unittest

from vibrochute.params import BadParameter
from vibrochute.stagedir import check_identity


def recorded(tmp, params, stage="vibrate"):
    with open(os.path.join(tmp, "meta.json"), "w") as f:
        json.dump({"stage": stage, "params": params}, f)


def written(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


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

    def test_a_profile_start_is_known_by_its_content_not_its_path(self):
        with tempfile.TemporaryDirectory() as tmp:
            profile = "phase_bin,z_mid,ux,phi\n0,0.5,0.1,0.58\n0,1.5,0.4,0.58\n"
            first = written(os.path.join(tmp, "first.csv"), profile)
            copy = written(os.path.join(tmp, "copy.csv"), profile)
            edited = written(os.path.join(tmp, "edited.csv"), profile.replace("0.4,", "0.5,"))
            recorded(tmp, {"theta": "24", "flow_init": first}, stage="flow")
            check_identity("flow", tmp, {"theta": "24", "flow_init": copy})
            for other in (edited, os.path.join(tmp, "missing.csv"), "bagnold", "rest"):
                with self.assertRaisesRegex(BadParameter, f"was run with flow_init={first}, now "
                                            f"asked for flow_init={other}"):
                    check_identity("flow", tmp, {"theta": "24", "flow_init": other})


if __name__ == "__main__":
    unittest.main()
