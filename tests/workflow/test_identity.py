"""vibrochute/stagedir.check_identity: a stage folder asked for another value of an
identity parameter is refused; a parameter the stage was recorded without counts as the
one way there was then (vib_from: nv, the NV flow), so a case run before VIB_FROM
existed is not relabelled as started from a neighbour. A flow warm-started from a profile
file is the same start when the file asked for now gives the bed the same u_x(z) (a copy
of the scene's default elsewhere, with the recorded file gone), another start when it
was edited (elsewhere or in place); a flow recorded without flow_init started from rest.
Also what a finished stage holds: final.restart, preferred to the periodic restart of the
same step (its cases and its pack need it by that name)."""
import json
import os
import tempfile
import unittest

from vibrochute.params import BadParameter
from vibrochute.stagedir import check_identity, own_restarts, prepare_flow_extension
from vibrochute.warm_start import warm_start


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

    def test_one_start_however_written(self):
        # 0.1-n8 at nphase 8 is the f = 0.1 case of the same bins: the start 0.1
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "24", "freq": "0.2", "nphase": "8", "vib_from": "0.1-n8"})
            check_identity("vibrate", tmp, {"theta": "24", "freq": "0.2", "nphase": "8", "vib_from": "0.1"})
            with self.assertRaisesRegex(BadParameter, "was run with vib_from=0.1-n8, now asked for vib_from=0.1-n4"):
                check_identity("vibrate", tmp, {"theta": "24", "freq": "0.2", "nphase": "8", "vib_from": "0.1-n4"})
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "24", "freq": "0.1", "nphase": "40", "vib_from": "0.1-n8"})
            with self.assertRaisesRegex(BadParameter, "was run with vib_from=0.1-n8, now asked for vib_from=0.1"):
                check_identity("vibrate", tmp, {"theta": "24", "freq": "0.1", "nphase": "40", "vib_from": "0.1"})

    def test_another_value_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "24", "freq": "0.1", "vib_from": "0.2"})
            with self.assertRaisesRegex(BadParameter, "was run with freq=0.1, now asked for freq=0.2"):
                check_identity("vibrate", tmp, {"theta": "24", "freq": "0.2", "vib_from": "0.2"})

    def test_a_profile_start_is_known_by_the_velocities_it_gave(self):
        with tempfile.TemporaryDirectory() as tmp:
            bed = {"Lx": "20", "Ly": "10", "theta": "24", "base_top": "4.0"}
            profile = "phase_bin,z_mid,ux,phi\n0,0.5,0.1,0.58\n0,1.5,0.4,0.58\n0,2.5,0.9,0.58\n"
            first = written(os.path.join(tmp, "first.csv"), profile)
            copy = written(os.path.join(tmp, "copy.csv"), profile)
            edited = written(os.path.join(tmp, "edited.csv"), profile.replace("0.4,", "0.5,"))

            def asked(path):
                params = dict(bed, flow_init=path)
                params["warm_ux"] = warm_start(params, {"bed_top": 6.5})[0]
                return params
            recorded(tmp, asked(first), stage="flow")
            os.remove(first)  # restored elsewhere: the file it started from is not there
            check_identity("flow", tmp, asked(copy))
            with self.assertRaisesRegex(BadParameter, f"was run with flow_init={first}, now asked "
                                        f"for flow_init={edited}, whose u_x.z. differs"):
                check_identity("flow", tmp, asked(edited))
            written(first, profile.replace("0.4,", "0.5,"))  # edited in place: another start
            with self.assertRaisesRegex(BadParameter, "whose u_x.z. differs"):
                check_identity("flow", tmp, asked(first))
            for other in ("bagnold", "rest"):
                with self.assertRaisesRegex(BadParameter, f"was run with flow_init={first}, now "
                                            f"asked for flow_init={other}"):
                    check_identity("flow", tmp, dict(bed, flow_init=other))
            with self.assertRaisesRegex(BadParameter, "now asked for flow_init=rest"):
                check_identity("flow", tmp, bed)  # no flow_init: from rest

    def test_a_flow_recorded_without_flow_init_started_from_rest(self):
        with tempfile.TemporaryDirectory() as tmp:
            recorded(tmp, {"theta": "19"}, stage="flow")
            check_identity("flow", tmp, {"theta": "19"})
            check_identity("flow", tmp, {"theta": "19", "flow_init": "rest"})
            with self.assertRaisesRegex(BadParameter, "was run with flow_init=rest, now asked for "
                                        "flow_init=bagnold"):
                check_identity("flow", tmp, {"theta": "19", "flow_init": "bagnold"})
    def test_a_bagnold_start_with_another_surface_velocity_is_another_start(self):
        with tempfile.TemporaryDirectory() as tmp:
            bed = {"Lx": "20", "Ly": "10", "theta": "24", "base_top": "4.0", "flow_init": "bagnold"}

            def asked(us):
                params = dict(bed, flow_init_us=us)
                params["warm_ux"] = warm_start(params, {"bed_top": 44.0})[0]
                return params
            recorded(tmp, asked("19.9"), stage="flow")
            check_identity("flow", tmp, asked("19.9"))
            with self.assertRaisesRegex(BadParameter, "whose u_x.z. differs"):
                check_identity("flow", tmp, asked("15"))

    def test_a_pruned_flow_extends_only_to_a_window_it_dumps_whole(self):
        with tempfile.TemporaryDirectory() as root:
            # nested as in a RUNS tree: check_flow_extension looks for cases beside the flow
            tmp = os.path.join(root, "theta24", "flow")
            os.makedirs(tmp)
            timing = {"theta": "24", "dt_max": "1e-3", "nv_dump_every": "100", "nv_sample_time": "200"}
            with open(os.path.join(tmp, "meta.json"), "w") as f:
                json.dump({"stage": "flow", "status": "done", "final_step": 500000,
                           "params": dict(timing, flow_time="500")}, f)
            os.makedirs(os.path.join(tmp, "dumps"))
            marker = written(os.path.join(tmp, "dumps", "PRUNED.txt"), "201 frames pruned\n")
            # flow_time 600: window 400-600 t0, of which 400-500 was pruned
            with self.assertRaisesRegex(BadParameter, "dumps were pruned .* window of flow_time=600 "
                                        "would begin before its final step 500000"):
                check_identity("flow", tmp, dict(timing, flow_time="600"), extend=True)
            longer = dict(timing, flow_time="700")  # window 500-700: dumped anew
            self.assertTrue(check_identity("flow", tmp, longer, extend=True))
            prepare_flow_extension(tmp, longer, None)
            self.assertFalse(os.path.exists(marker))

    def test_final_restart_wins_a_tie_with_the_periodic_restart_of_its_step(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "meta.json"), "w") as f:
                json.dump({"stage": "flow", "status": "done", "final_step": 3000000, "params": {}}, f)
            os.makedirs(os.path.join(tmp, "restart"))
            for name in ("restart/state.2900000.restart", "restart/state.3000000.restart", "final.restart"):
                written(os.path.join(tmp, name), "x")
            self.assertEqual(own_restarts(tmp)[-1], (3000000, os.path.join(tmp, "final.restart")))


if __name__ == "__main__":
    unittest.main()
