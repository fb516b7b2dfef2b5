"""A finished vibrated case judged again by the steady test in force on the bulk series
it keeps (bulk_series.csv) where its dumps are gone (pruned, or never here: it came
packed from another machine), so that make cannot judge it again. Its profiles stay as
sampled (no dumps to average anew): the new verdict says where the test in force starts
the steady window, profiles.json where the profiles averaged from; the earlier verdict
is kept beside it (steady-earlier.json and .csv). chutepost runs on a copy of the series
in a scratch folder: the stage's files change only by whole-file renames.

Such a verdict's first_dumped_time is null (no frame dumped since): workflow/auto_cycles.py
refuses a pruned case, so no sample is counted from it."""
import os
import shutil
import subprocess
import tempfile

from .files import load_json
from .stagedir import BULK_SERIES, dumps_pruned
from .steady_test import steady_command, test_in_force

KEPT = {"steady.json": "steady-earlier.json", "steady.csv": "steady-earlier.csv"}


class CannotRejudge(Exception):
    """A stage that cannot or need not be judged again, or a chutepost that failed."""


def refusal(stage_dir, meta, verdict, times):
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
    # a run asked with other blocks or windows (BLOCK_TIME, MIN_TIME, STEADY_ARGS) is not
    # silently judged at the scene's
    for key in ("block_time", "min_time"):
        if verdict.get(key) is not None and abs(float(verdict[key]) - times[key]) > 1e-9:
            return (f"its verdict used {key} {verdict[key]:g} t0, the scene's is {times[key]:g}: "
                    "judge it with chutepost steady and the options it was run with")
    return None


def rejudge(stage_dir, chutepost):
    """Judge the stage by the test in force: (earlier verdict, new verdict, whether the
    stage's verdict changed). Raises CannotRejudge with the reason when the stage cannot
    be judged again or chutepost fails (the stage then untouched)."""
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    verdict = load_json(os.path.join(stage_dir, "steady.json"))
    theta = (meta or {}).get("params", {}).get("theta", (meta or {}).get("theta"))
    times = test_in_force(meta["scene"], meta.get("accuracy", "reference"), theta) if meta else None
    why = refusal(stage_dir, meta, verdict, times)
    if why:
        raise CannotRejudge(f"{stage_dir}: {why}")
    with tempfile.TemporaryDirectory(prefix="rejudge-", dir=stage_dir) as scratch:
        series = os.path.join(scratch, BULK_SERIES)
        shutil.copy2(os.path.join(stage_dir, BULK_SERIES), series)
        res = subprocess.run(steady_command(chutepost, stage_dir, times, series=series,
                                            output=os.path.join(scratch, "steady.csv")),
                             capture_output=True, text=True)
        if res.returncode != 0:
            raise CannotRejudge(f"{stage_dir}: chutepost steady failed: {res.stderr.strip()}")
        new = load_json(os.path.join(scratch, "steady.json"))
        if new == verdict:
            return load_json(os.path.join(stage_dir, KEPT["steady.json"])) or verdict, verdict, False
        keep_earlier(stage_dir, scratch)
        for name in KEPT:
            os.replace(os.path.join(scratch, name), os.path.join(stage_dir, name))
    return load_json(os.path.join(stage_dir, KEPT["steady.json"])), new, True


def keep_earlier(stage_dir, scratch):
    """Copy the stage's first verdict to steady-earlier.*, each through a whole-file rename,
    once: judged again later (another chutepost), the first stays the earlier one."""
    if os.path.exists(os.path.join(stage_dir, KEPT["steady.json"])):
        return
    # the .csv first: an interruption between the two leaves no .json, so a rerun copies both
    for name in ("steady.csv", "steady.json"):
        source = os.path.join(stage_dir, name)
        if os.path.exists(source):
            staged = os.path.join(scratch, "earlier-" + name)
            shutil.copy2(source, staged)
            os.replace(staged, os.path.join(stage_dir, KEPT[name]))


def verdict_text(verdict):
    """'steady from X t0' or 'not steady' of a steady.json."""
    return f"steady from {verdict['from_first_time']:.4g} t0" if verdict.get("steady") else "not steady"
