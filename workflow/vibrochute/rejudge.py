"""A finished vibrated case judged again by the steady test in force on the bulk series
it keeps (bulk_series.csv) where its dumps are gone (pruned, or never here: it came
packed from another machine), so that make cannot judge it again. Its profiles stay as
sampled (no dumps to average anew): the new verdict says where its steady window starts,
the profiles' window (profiles.json) where they averaged from; the earlier verdict is
kept beside it (steady-earlier.json and .csv)."""
import os
import shutil
import subprocess

from .files import load_json
from .params import BadParameter, resolve_params
from .stagedir import BULK_SERIES, dumps_pruned
from .steady_test import by_equivalence_test, scene_times, steady_command

KEPT = {"steady.json": "steady-earlier.json", "steady.csv": "steady-earlier.csv"}


def test_in_force(meta):
    """The steady test's durations and tolerance in force for a stage: its scene's and
    preset's now, at its angle (what a case run today would be judged by)."""
    params = meta.get("params", {})
    return scene_times(resolve_params(meta["scene"], meta.get("accuracy", "reference"),
                                      {"theta": params.get("theta", meta.get("theta"))}))


def refusal(stage_dir, meta, verdict):
    """Why a stage cannot or need not be judged again (None: it can)."""
    if not meta or meta.get("stage") != "vibrate":
        return "not a vibrated stage (no meta.json of stage vibrate)"
    if not os.path.exists(os.path.join(stage_dir, "done.cauto")):
        return "not a finished CYCLES=auto case (no done.cauto): make judges it while it runs"
    if not dumps_pruned(stage_dir):
        return "its dumps are still here (no dumps/PRUNED.txt): make judges it again itself"
    if not os.path.exists(os.path.join(stage_dir, BULK_SERIES)):
        return f"no {BULK_SERIES}: nothing kept to judge"
    if verdict is None:
        return "no steady.json: never judged"
    return None


def rejudge(stage_dir, chutepost):
    """Judge the stage by the test in force; returns (earlier verdict, new verdict), the
    same twice when the test in force already wrote it at today's tolerance. Raises
    BadParameter with the reason when the stage cannot be judged again; a chutepost
    failure leaves the earlier verdict in place."""
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    verdict = load_json(os.path.join(stage_dir, "steady.json"))
    why = refusal(stage_dir, meta, verdict)
    if why:
        raise BadParameter(f"{stage_dir}: {why}")
    times = test_in_force(meta)
    if by_equivalence_test(verdict) and verdict.get("criteria", {}).get("rel_tol") == times["rel_tol"]:
        return verdict, verdict
    kept = os.path.join(stage_dir, "steady-earlier.json")
    if not os.path.exists(kept):  # the first verdict stays the earlier one, however often run
        for name, earlier in KEPT.items():
            if os.path.exists(os.path.join(stage_dir, name)):
                shutil.copy2(os.path.join(stage_dir, name), os.path.join(stage_dir, earlier))
    res = subprocess.run(steady_command(chutepost, stage_dir, times), capture_output=True, text=True)
    if res.returncode != 0:
        raise BadParameter(f"{stage_dir}: chutepost steady failed: {res.stderr.strip()}")
    return load_json(kept), load_json(os.path.join(stage_dir, "steady.json"))
