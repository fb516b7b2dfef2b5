"""Run one LIGGGHTS stage of a vibrochute case: validate, (re)start, monitor, record.

    stage.py STAGE --dir DIR [--upstream DIR] [--scene NAME] [--accuracy NAME] [--var NAME=VALUE ...]

STAGE is base, bed, flow or vibrate (decks/in.STAGE). The stage runs in DIR: restarts
in DIR/restart, dumps in DIR/dumps, the LIGGGHTS log in DIR/log.lammps, the metadata
of the parameters actually used in DIR/meta.json, and a stamp file (--stamp) once it
has finished. Re-running the same command after an interruption continues from the
newest restart in DIR; a finished stage is not run again (a vibrate stage asked for
more cycles continues from where it ended). Parameters are checked before any step
runs. Exit status: 0 done, 2 bad parameters, 3 LIGGGHTS failed, 130 interrupted.
"""

import argparse
import os
import shlex
import signal
import sys
import time

from . import liggghts
from .files import load_json, write_atomic, write_json, write_plane_stl
from .layout import DECKS, STAGES, BadParameter
from .params import DEFAULTS, number, stage_params, validate
from .record import done_record, extension_history, printed_record, running_record
from .stagedir import (RUNNING_RESTARTS, check_identity, keep_attempt, own_restarts,
                       prepare_flow_extension, prune_restarts)
from .warm_start import WarmStartError, warm_start

def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", choices=STAGES)
    p.add_argument("--dir", required=True, help="stage directory")
    p.add_argument("--upstream", help="directory of the previous stage (its final.restart)")
    p.add_argument("--scene", default="paper", help="scene preset (workflow/scenes/NAME.vars)")
    p.add_argument("--accuracy", default="reference",
                   help="accuracy preset (workflow/presets/NAME.vars; docs/measured/accuracy.md)")
    p.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                   help="deck parameter (repeatable); overrides the scene")
    p.add_argument("--mpirun", default=os.environ.get("MPIRUN", "mpirun -np 2"),
                   help="launcher prefix (default: $MPIRUN or 'mpirun -np 2'; '' = serial)")
    p.add_argument("--liggghts", default=os.environ.get("LIGGGHTS", "liggghts"))
    p.add_argument("--stamp", help="file to create when the stage has finished")
    p.add_argument("--extend", action="store_true",
                   help="flow: continue a finished stage to a longer flow_time")
    return p.parse_args(argv)


def collect_params(args):
    return stage_params(args.stage, args.scene, args.accuracy, args.var)


def upstream_restart(args, params):
    """The previous stage's final.restart, or None for a stage that makes a new box."""
    mode = params.get("mode", DEFAULTS["mode"])
    if args.stage == "base" or (args.stage == "bed" and mode == "mesh"):
        return None
    if not args.upstream:
        raise BadParameter(f"stage {args.stage} needs --upstream (the previous stage)")
    path = os.path.join(os.path.abspath(args.upstream), "final.restart")
    if not os.path.exists(path):
        raise BadParameter(f"parameter restart_in={path}: input restart not "
                           f"found (run the previous stage first)")
    return path


def set_warm_start(args, params):
    """The flow stage's warm start: the u_x(z) formula the deck applies (params warm_ux,
    by which a flow's identity knows its start) and its meta.json record (or None)."""
    if args.stage != "flow":
        return None
    bed_meta = load_json(os.path.join(os.path.abspath(args.upstream), "meta.json")) or {}
    formula, record = warm_start(params, bed_meta.get("scene_info", {}))
    if formula:
        params["warm_start"], params["warm_ux"] = "1", formula
    return record


def prepare_folder(args, stage_dir, params):
    """restart/ and dumps/, the mesh base's STL and the new-box flag."""
    for sub in ("restart", "dumps"):
        os.makedirs(os.path.join(stage_dir, sub), exist_ok=True)
    mode = params.get("mode", DEFAULTS["mode"])
    if mode == "mesh" and "mesh_file" not in params:
        stl = os.path.join(stage_dir, "base_plane.stl")
        write_plane_stl(stl, number(params, "Lx"), number(params, "Ly"), number(params, "base_top"))
        params["mesh_file"] = stl
    if args.stage == "bed" and mode == "mesh":
        params["new_box"] = "1"


def liggghts_command(args, stage_dir, params, restart_in, resume):
    run_vars = dict(params)
    run_vars.update({"restart_in": restart_in, "resume": "1" if resume else "0",
                     "outdir": stage_dir, "deckdir": DECKS})
    cmd = shlex.split(args.mpirun) + ["stdbuf", "-o0", "-e0", args.liggghts,
                                      "-in", os.path.join(DECKS, f"in.{args.stage}"),
                                      "-log", os.path.join(stage_dir, "log.lammps"), "-echo", "none"]
    for name, value in sorted(run_vars.items()):
        cmd += ["-var", name, str(value)]
    return cmd


def meta_keeper(stage_dir, record_so_far):
    """on_thermo's meta.json job: while a stage runs, rewrite its meta.json whenever the
    deck has printed more (VC-META), from the dumps' columns on, as record_so_far(printed)
    (record.printed_record), so that its frames so far can be post-processed. None:
    nothing to keep (a finished record being continued with more cycles stays as it is)."""
    last, failed = {}, []

    def keep(printed):
        if record_so_far is None or "atom_columns" not in printed or printed == last or failed:
            return
        last.clear()
        last.update(printed)
        try:
            write_json(os.path.join(stage_dir, "meta.json"), record_so_far(printed))
        except Exception as exc:  # noqa: BLE001 (a convenience must not stop the run)
            failed.append(exc)
            print(f"stage.py: warning: {stage_dir}/meta.json not completed while running ({exc}); "
                  "the finished stage's record is written (or refused) at its end", file=sys.stderr)
    return keep


def run_attempts(args, stage_dir, params, first_restart, label, keep_meta):
    """Run the deck, resuming from the newest restart, until it finishes; a restart that
    LIGGGHTS cannot read is set aside once and the one before it tried. keep_meta(printed)
    runs after every thermo row (meta_keeper). Returns (exit status for main or None, the
    run's result)."""
    total_key = {"flow": "flow_steps", "vibrate": "vib_steps"}.get(args.stage)
    log_path = os.path.join(stage_dir, "log.lammps")
    attempts = 0

    def on_thermo(_step, printed):
        prune_restarts(stage_dir, keep=RUNNING_RESTARTS, running=True)
        keep_meta(printed)
    while True:
        restarts = own_restarts(stage_dir) if args.stage != "base" else []
        resume = bool(restarts)
        restart_in = restarts[-1][1] if resume else (first_restart or "none")
        # keep every attempt's log and energy budget (LIGGGHTS would overwrite them)
        for kept in (log_path, os.path.join(stage_dir, "energy.txt")):
            keep_attempt(kept)
        if resume:
            print(f"[{label}] resuming from {os.path.relpath(restart_in)} (step {restarts[-1][0]})",
                  file=sys.stderr)
        # in the stage's folder: what LIGGGHTS writes beside the named files (a forced
        # restart after an error, restart_forced_liggghts_PID.data) stays with the stage
        result = liggghts.run(liggghts_command(args, stage_dir, params, restart_in, resume), label,
                              total_key=total_key, cwd=stage_dir,
                              on_thermo=on_thermo)
        if not result.failed:
            return None, result
        rc, error = result.returncode, result.error
        if result.interrupted or rc in (-signal.SIGINT, 130, -signal.SIGTERM) or (error is None and rc < 0):
            print(f"[{label}] interrupted; run the same command again to resume from the "
                  "newest restart", file=sys.stderr)
            return 130, result
        if resume and not result.saw_thermo and attempts == 0 and "restart" in (error or "").lower():
            print(f"[{label}] restart {restart_in} is unreadable ({error}); setting it aside "
                  "and trying the previous one", file=sys.stderr)
            os.replace(restart_in, restart_in + ".bad")
            attempts += 1
            continue
        hint = ""
        if "Lost atoms" in (error or ""):
            hint = ("\n  lost atoms mean the run blew up: time step too large for the contact "
                    "stiffness, or contacts too soft")
        print(f"stage.py {args.stage}: LIGGGHTS failed (exit {rc}) in {stage_dir}: {error}{hint}\n"
              f"  full log: {log_path}", file=sys.stderr)
        return 3, result


def printed_values(result):
    """What the deck printed (VC-META) and the loop's throughput."""
    printed = dict(result.meta)
    if result.loop_time_s > 0:
        printed["loop_time_s"] = result.loop_time_s
        printed["atom_steps_per_s"] = result.atom_steps / result.loop_time_s
    return printed


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    stage_dir = os.path.abspath(args.dir)
    label = f"{args.stage} {os.path.relpath(stage_dir)}"
    try:
        params = collect_params(args)
        validate(args.stage, params)
        first_restart = upstream_restart(args, params)  # refuses a missing --upstream first
        warm_record = set_warm_start(args, params)
        extending = check_identity(args.stage, stage_dir, params, args.extend)
        prepare_folder(args, stage_dir, params)
    except (BadParameter, WarmStartError) as exc:
        print(f"stage.py {args.stage}: error: {exc}", file=sys.stderr)
        return 2

    old_meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    if extending:
        prepare_flow_extension(stage_dir, params, args.stamp)
        print(f"[{label}] continuing from flow_time={old_meta['params']['flow_time']} to "
              f"{params['flow_time']} t0", file=sys.stderr)
    run = {"stage": args.stage, "scene": args.scene, "accuracy": args.accuracy,
           "launcher": args.mpirun}
    running = running_record(args.stage, params, old_meta, extending)
    if running:
        write_json(os.path.join(stage_dir, "meta.json"), running)
    keep_meta = meta_keeper(stage_dir, None if running is None else (
        lambda printed: printed_record(run, params, printed, args.upstream, warm_record, running)))
    status, result = run_attempts(args, stage_dir, params, first_restart, label, keep_meta)
    if status is not None:
        return status

    try:
        meta = done_record(run, params, printed_values(result), args.upstream, warm_record,
                           extension_history(old_meta, extending))
    except BadParameter as exc:
        print(f"stage.py {args.stage}: error in {stage_dir}: {exc}\n  full log: "
              f"{os.path.join(stage_dir, 'log.lammps')}", file=sys.stderr)
        return 3
    write_json(os.path.join(stage_dir, "meta.json"), meta)
    prune_restarts(stage_dir)
    if args.stamp:
        write_atomic(args.stamp, time.strftime("%Y-%m-%dT%H:%M:%S\n"))
    print(f"[{label}] done", file=sys.stderr)
    return 0
