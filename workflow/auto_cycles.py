#!/usr/bin/env python3
"""Run a vibrate stage until it is steady, then sample it (CYCLES=auto). Durations are
physical times in t0, converted to whole cycles of the case's frequency: the flow
relaxes on its own time scale (218 t0 on the paper scene), whatever the period.

Runs the stage (workflow/stage.py) in chunks of --chunk-time t0; after each chunk asks
`chutepost steady --block-time B --min-time W` whether the bulk series, averaged over
blocks of B t0, have been free of a trend over a window of at least W t0; stops once
--sample-time t0 have been run after the steady start, or says so and exits 5 when
--max-time passes without that (recorded in DIR/stopped.json). Defaults: the scene's vib_chunk_time, vib_sample_time,
vib_max_time, steady_block_time, steady_min_time (workflow/scenes/NAME.vars). Every
chunk is resumable like any stage. The steady start is in DIR/steady.json (from_time),
which `chutepost profiles --from-steady` reads so that only the steady part is averaged.

    auto_cycles.py --dir DIR --chutepost BIN [stage.py vibrate options ...]
"""
import argparse
import json
import math
import os
import subprocess
import sys

from vibrochute.files import load_json, write_atomic
from vibrochute.layout import ROOT
from vibrochute.params import BadParameter, number
from vibrochute.stage import collect_params, parse_args
from vibrochute.stagedir import STOPPED, dumps_pruned, held_steps
from vibrochute.steady_test import TIMES, scene_times, steady_command


def times_of(stage_args, given):
    """The durations in t0 and drift tolerance (vibrochute.steady_test.scene_times) of the
    scene the stage options name, and f."""
    params = collect_params(parse_args(["vibrate", "--dir", ".", *stage_args]))
    return scene_times(params, given), number(params, "freq")


def sampled_time(steady, ran):
    """t0 of the sample a steady run holds: from the steady start, or from the first frame
    still dumped when the frames before it are gone (the run came from a packed state),
    to the end of the run ran t0; 0 when not steady."""
    if not steady["steady"]:
        return 0.0
    if "first_dumped_time" not in steady:  # written before chutepost kept bulk series
        return max(0.0, ran - steady["from_first_time"])
    first = steady["first_dumped_time"]
    if first is None:  # no frame dumped since the resume (null: chutepost's NaN)
        return 0.0
    return max(0.0, ran - max(steady["from_first_time"], first))


def cycles_done(stage_dir):
    """Cycles a vibrate stage already holds or has begun (0 for a new one): up to its newest
    restart, which an interrupted chunk leaves beyond meta.json's final_step (else the
    first steadiness check after a resume is labelled with the shorter run)."""
    meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    vib = meta.get("vibration")
    if not vib or meta.get("final_step") is None:
        return 0
    # a restart inside a cycle (restart_every is not a whole number of periods) holds
    # that cycle begun: the stage must be asked to finish it
    return -(-held_steps(stage_dir) // int(vib["period_steps"]))


def record_stop(path, times, ran, steady, after):
    """DIR/stopped.json: the case stopped at its --max-time (vibrochute.stagedir.stopped),
    with what it had: how long it ran, whether the test found it steady, the t0 sampled."""
    meta = load_json(os.path.join(os.path.dirname(path), "meta.json")) or {}
    record = {"max_time": times["max_time"], "sample_time": times["sample_time"], "ran_t0": ran,
              "final_step": meta.get("final_step"), "steady": bool(steady["steady"]), "sampled_t0": after}
    write_atomic(path, json.dumps(record, indent=1) + "\n")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dir", required=True)
    p.add_argument("--chutepost", required=True)
    for key in TIMES:
        p.add_argument(f"--{key.replace('_', '-')}", type=float, help=f"t0 (default: the scene's {TIMES[key]})")
    p.add_argument("--steady-args", default="", help="further options of chutepost steady, e.g. '--rel-tol 1e-3'")
    p.add_argument("--stamp")
    a, stage_args = p.parse_known_args()
    try:
        t, freq = times_of(stage_args, vars(a))
    except BadParameter as exc:
        sys.exit(f"auto_cycles: {exc}")
    if dumps_pruned(a.dir):
        # its results stand; with no dumps left a steady test would count no sample and
        # extend a finished case
        sys.exit(f"auto_cycles: {a.dir}: its dumps were pruned (dumps/PRUNED.txt): a finished "
                 "case, not run again (to judge it by the steady test in force on its kept bulk series: "
                 "workflow/rejudge_steady.py; to run it anew, remove the folder)")
    to_cycles = lambda time: max(1, math.ceil(time * freq - 1e-9))  # noqa: E731
    chunk, most = to_cycles(t["chunk_time"]), to_cycles(t["max_time"])
    # a case run before (an earlier auto run that stopped, or CYCLES=N) continues from
    # the cycles it holds
    cycles = max(chunk, cycles_done(a.dir))
    label = f"[auto {os.path.relpath(a.dir)}]"
    # a record of an earlier stop stays until the next stop rewrites it: it names the run
    # it stopped (final_step), so once the case has gone on it no longer applies
    stop_record = os.path.join(a.dir, STOPPED)
    while True:
        cmd = [sys.executable, os.path.join(ROOT, "workflow", "stage.py"), "vibrate", "--dir", a.dir,
               *stage_args, "--var", f"cycles={cycles}"]
        rc = subprocess.run(cmd).returncode
        if rc != 0:
            return rc
        res = subprocess.run(steady_command(a.chutepost, a.dir, t, a.steady_args), capture_output=True, text=True)
        if res.returncode != 0:
            sys.stderr.write(res.stderr)
            return res.returncode
        steady = load_json(os.path.join(a.dir, "steady.json"))
        if steady is None:
            sys.exit(f"auto_cycles: {a.dir}/steady.json: not written by chutepost steady")
        ran = cycles / freq
        after = sampled_time(steady, ran)
        print(f"{label} {ran:g} t0 ({cycles} cycles): "
              + (f"steady from t = {steady['from_first_time']:g} t0, {after:g} t0 sampled"
                 if steady["steady"] else "not steady yet"), file=sys.stderr)
        if steady["steady"] and after >= t["sample_time"] - 1e-9:
            break
        if cycles >= most:
            print(f"{label} not steady with {t['sample_time']:g} t0 to sample within --max-time "
                  f"{t['max_time']:g} t0; stopping (the run so far is kept; raise MAX_TIME to go on)",
                  file=sys.stderr)
            record_stop(stop_record, t, ran, steady, after)
            return 5
        # steady: the cycles still to sample; not yet: another chunk
        cycles = min(most, cycles + (to_cycles(t["sample_time"] - after) if steady["steady"] else chunk))
    if a.stamp:
        write_atomic(a.stamp, f"{cycles}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
