"""chutepost steady as the pipeline asks it of a vibrated case (CYCLES=auto,
workflow/auto_cycles.py; and again on a finished case's kept bulk series,
workflow/rejudge_steady.py): the scene's durations in t0 and drift tolerance, and
whether a verdict was written by the test in force."""
import os
import shlex

from .params import BadParameter, resolve_params
from .stagedir import BULK_SERIES

# the durations of a CYCLES=auto case, in t0: command-line option -> the scene's name
TIMES = {"chunk_time": "vib_chunk_time", "sample_time": "vib_sample_time",
         "max_time": "vib_max_time", "block_time": "steady_block_time",
         "min_time": "steady_min_time"}


def scene_times(params, given=None):
    """The durations in t0 (`given`, by TIMES' keys, else the scene's `params`) and the
    scene's drift tolerance of the steady test (steady_rel_tol, 0 when it has none)."""
    given = given or {}
    out = {"rel_tol": float(params.get("steady_rel_tol", 0))}
    for key, scene_key in TIMES.items():
        value = given.get(key) if given.get(key) is not None else params.get(scene_key)
        if value is None:
            raise BadParameter(f"no --{key.replace('_', '-')} and no {scene_key} in the scene")
        out[key] = float(value)
        if not out[key] > 0:
            raise BadParameter(f"--{key.replace('_', '-')}={value} must be > 0 (t0)")
    return out


def test_in_force(scene, accuracy, theta):
    """The durations and tolerance in force for a case of the scene and preset at the
    angle: what a case run today would be judged by (without BLOCK_TIME, STEADY_ARGS)."""
    return scene_times(resolve_params(scene, accuracy, {"theta": theta}))


def steady_command(chutepost, stage_dir, times, steady_args="", series=None, output=None):
    """chutepost steady on the stage, its per-frame series kept in the stage's folder
    (BULK_SERIES: a case packed to cross machines without its early dumps is still judged
    on its whole history, workflow/pack_state.py): blocks of block_time, a window of at
    least min_time t0 and no smaller fraction of the run (the run starts with the
    transient, so a share of it is no criterion: --min-fraction 0), the scene's tolerance
    of the equivalence test (steady_rel_tol: every series at rest, or its change over the
    window and that change's SE within the tolerance; docs/pipeline.md "CYCLES=auto"); an
    option of steady_args replaces the default (chutepost takes each once). series, output:
    another bulk series (default: the stage's) and series CSV (default: the stage's
    steady.csv, its verdict steady.json beside it)."""
    extra = shlex.split(steady_args)
    defaults = {"--block-time": repr(times["block_time"]), "--min-time": repr(times["min_time"]),
                "--min-fraction": "0", "--rel-tol": repr(times["rel_tol"])}
    given = {x.split("=")[0] for x in extra if x.startswith("--")}
    cmd = [chutepost, "steady", "--run", stage_dir, "--bulk-series", series or os.path.join(stage_dir, BULK_SERIES)]
    if output:
        cmd += ["-o", output]
    for option, value in defaults.items():
        if option not in given:
            cmd += [option, value]
    return cmd + extra


def by_equivalence_test(verdict):
    """Whether a steady.json was written by the steady test in force, the equivalence test
    with its blocks' autocorrelation measured (every series' test has se_inflation), not
    by the earlier one (a slope within 2.5 SE or a change below the tolerance) nor by the
    first equivalence test (an absolute floor, no cap)."""
    tests = (verdict or {}).get("tests") or {}
    return bool(tests) and all("se_inflation" in t for t in tests.values())
