"""A stage folder: its restarts (restart/state.STEP.restart, final.restart), its dumps
(dumps/KIND.STEP.EXT), its kept logs, what it holds (identity) and how a finished flow
stage is continued to a longer flow_time."""
import glob
import math
import os
import re

from .files import load_json
from .params import IDENTITY, IDENTITY_UNSET, BadParameter, number, phase_locking, start_identity
from .warm_start import start_kind

def held_steps(stage_dir):
    """The steps a stage holds: up to its newest restart, which an interrupted run leaves
    beyond meta.json's final_step (the last run that finished); 0 for a new stage."""
    return max([0] + [step for step, _ in own_restarts(stage_dir)])


def dumps_pruned(stage_dir):
    """Whether a stage's dumps were pruned (make prune-dumps, or it travelled without
    them: pack_state.py): its results stand and nothing is left to judge them again."""
    return os.path.exists(os.path.join(stage_dir, "dumps", "PRUNED.txt"))


def auto_in_progress(stage_dir):
    """A CYCLES=auto case not finished: it keeps a bulk series and has no stamp done.cauto
    yet (between chunks its status is done; a stamp of an earlier fixed CYCLES may stay)."""
    return (os.path.exists(os.path.join(stage_dir, BULK_SERIES))
            and not os.path.exists(os.path.join(stage_dir, "done.cauto")))


def stage_finished(stage_dir, meta=None):
    """Done and stamped by make (done, done.c<N>, done.cauto), and, for a flow or vibrate
    stage, holding nothing beyond its final step: a stage being continued (a CYCLES=auto
    case between or inside its chunks, more cycles, a longer flow) has status done from
    its last run but is not finished. Base and bed are never continued (they keep their
    periodic restarts and record no final step)."""
    meta = meta if meta is not None else load_json(os.path.join(stage_dir, "meta.json"))
    if not meta or meta.get("status") != "done" or not glob.glob(os.path.join(stage_dir, "done*")):
        return False
    if meta.get("stage") not in ("flow", "vibrate"):
        return True
    return not auto_in_progress(stage_dir) and held_steps(stage_dir) <= int(meta.get("final_step") or 0)


def own_restarts(stage_dir):
    """(step, path) of this stage's restarts, newest last."""
    found = []
    rdir = os.path.join(stage_dir, "restart")
    if os.path.isdir(rdir):
        for name in os.listdir(rdir):
            m = re.fullmatch(r"state\.(\d+)\.restart", name)
            if m and os.path.getsize(os.path.join(rdir, name)) > 0:
                found.append((int(m.group(1)), os.path.join(rdir, name)))
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    final = os.path.join(stage_dir, "final.restart")
    if meta and meta.get("final_step") is not None and os.path.exists(final):
        found.append((int(meta["final_step"]), final))
    # final.restart wins a tie with the periodic restart of its step: a finished stage's
    # downstream stages (and a pack of it) need it by that name
    return sorted(found, key=lambda sp: (sp[0], sp[1] == final))


def check_identity(stage, stage_dir, params, extend=False):
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if not meta:
        return
    old = meta.get("params", {})
    for name in IDENTITY[stage]:
        if name == "flow_init":
            check_flow_start(stage_dir, old, params)
            continue
        a, b = old.get(name, IDENTITY_UNSET.get(name)), params.get(name)
        if name == "vib_from" and a is not None and b is not None:
            same = start_identity(a, old.get("nphase")) == start_identity(b, params.get("nphase"))
        else:
            same = a == b
        if a is not None and b is not None and not same:
            raise BadParameter(f"{stage_dir} was run with {name}={a}, now asked for {name}={b}; "
                               "use another RUNS directory or remove that one")
    if (stage == "flow" and old.get("flow_time") is not None and "flow_time" in params
            and number(old, "flow_time") != number(params, "flow_time")):
        return check_flow_extension(stage_dir, meta, params, extend)
    if stage == "vibrate" and meta.get("final_step") is not None:
        _, _, period_steps = phase_locking(params)
        wanted = number(params, "cycles", int) * period_steps
        if wanted < held_steps(stage_dir):
            held = held_steps(stage_dir)
            done = -(-held // period_steps)  # a cycle begun must be finished
            raise BadParameter(f"{stage_dir} already holds {held / period_steps:g} cycles; asked "
                               f"for cycles={params.get('cycles')}: ask for at least {done} (more "
                               "continue it)")
    return False


def check_flow_start(stage_dir, old, params):
    """A flow's start (flow_init: rest when not given, bagnold, or a profile file) must be
    the one it was run with. A warm start is the u_x(z) it gave the bed (params warm_ux):
    the same profile file elsewhere (a copy, another machine) is the same start, an edited
    one is not, nor a Bagnold start with another u_s."""
    a, b = old.get("flow_init") or "rest", params.get("flow_init") or "rest"
    if start_kind(a) != start_kind(b):
        raise BadParameter(f"{stage_dir} was run with flow_init={a}, now asked for flow_init={b}; "
                           "use another RUNS directory or remove that one")
    if start_kind(a) != "rest" and old.get("warm_ux") != params.get("warm_ux"):
        raise BadParameter(f"{stage_dir} was run with flow_init={a}, now asked for "
                           f"flow_init={b}, whose u_x(z) differs from the one the run "
                           "started with; use another RUNS directory or remove that one")


def flow_steps(params):
    """(sample_from, flow_steps) as decks/in.flow computes them: whole dump intervals."""
    dt, every = number(params, "dt_max"), number(params, "nv_dump_every", int)
    sample = math.ceil(number(params, "nv_sample_time") / dt / every) * every
    total = math.ceil(number(params, "flow_time") / dt / every) * every
    return total - sample, total


def check_flow_extension(stage_dir, meta, params, extend):
    """A finished flow stage asked for a longer flow_time continues (with --extend) from
    its final state; True when it will. Refused: an unfinished stage, a shorter time,
    no --extend, or vibrated cases that started from the present final state."""
    old_time = meta["params"]["flow_time"]
    asked = params.get("flow_time")
    final = meta.get("final_step")
    if meta.get("status") != "done" or final is None:
        raise BadParameter(f"{stage_dir} was run with flow_time={old_time} and did not finish; "
                           f"finish it with flow_time={old_time} first (now asked for {asked})")
    if flow_steps(params)[1] < int(final):
        raise BadParameter(f"{stage_dir} already holds flow_time={old_time} (step {final}); asked "
                           f"for flow_time={asked}: ask for at least {old_time} (more continue it)")
    if dumps_pruned(stage_dir) and flow_steps(params)[0] < int(final):
        raise BadParameter(f"{stage_dir}: its dumps were pruned (dumps/PRUNED.txt), and the sample "
                           f"window of flow_time={asked} would begin before its final step {final}: "
                           f"ask for at least {old_time} + nv_sample_time, whose window it dumps anew")
    if not extend:
        raise BadParameter(f"{stage_dir} was run with flow_time={old_time}, now asked for "
                           f"flow_time={asked}; to continue it to {asked}, pass --extend "
                           f"(make extend-flow FLOW_TIME={asked}), or use another RUNS directory")
    cases = sorted(os.path.dirname(os.path.dirname(m)) for m in
                   glob.glob(os.path.join(os.path.dirname(stage_dir), "*", "vibrate", "meta.json")))
    if cases:
        raise BadParameter(f"extending {stage_dir} would change the starting state of the vibrated "
                           f"cases {', '.join(cases)}; remove them first or use another RUNS directory")
    return True


def prepare_flow_extension(stage_dir, params, stamp):
    """Before a flow stage continues: its stamp goes (make must not see a finished stage
    while it runs), the NV dumps before the new sample window move to
    dumps.before<step>/ (kept: nothing a user ran is lost), and a pruned stage's marker
    goes (its new window is dumped whole: check_flow_extension)."""
    if stamp and os.path.exists(stamp):
        os.remove(stamp)
    sample_from, _ = flow_steps(params)
    dumps = os.path.join(stage_dir, "dumps")
    aside = os.path.join(stage_dir, f"dumps.before{sample_from}")
    for name in sorted(os.listdir(dumps)) if os.path.isdir(dumps) else []:
        m = re.match(r"[a-z]+\.(\d+)\.", name)
        if m and int(m.group(1)) < sample_from:
            os.makedirs(aside, exist_ok=True)
            os.replace(os.path.join(dumps, name), os.path.join(aside, name))
    if dumps_pruned(stage_dir):  # the new window is dumped anew: its results can be made again
        os.remove(os.path.join(dumps, "PRUNED.txt"))


def keep_attempt(path):
    """Move path aside as path.1, path.2, ... (the first free number)."""
    if not os.path.exists(path):
        return
    k = 1
    while os.path.exists(f"{path}.{k}"):
        k += 1
    os.replace(path, f"{path}.{k}")


RUNNING_RESTARTS = 3
# chutepost steady's per-frame series of a CYCLES=auto case (workflow/auto_cycles.py): its
# history once early dumps are gone (pruned, or left behind by workflow/pack_state.py)
BULK_SERIES = "bulk_series.csv"

# A CYCLES=auto case that auto_cycles stopped at its --max-time without a steady sample:
# written by the step that gave up, so that a report can tell a case that stopped for
# good from one between chunks (MAX_TIME is a make option, not in meta.json)
STOPPED = "stopped.json"
STOP_KEYS = {"max_time", "sample_time", "ran_t0", "final_step", "steady", "sampled_t0"}


def stopped(stage_dir, meta=None):
    """The record auto_cycles wrote when it stopped this case at its --max-time, while it
    still holds the same run (nothing beyond that final step; a case continued with a
    larger MAX_TIME has moved on), else None."""
    path = os.path.join(stage_dir, STOPPED)
    record = load_json(path)
    meta = meta if meta is not None else load_json(os.path.join(stage_dir, "meta.json"))
    if record is None or not meta or meta.get("status") != "done":
        return None  # none, or a run going on
    fields = record if isinstance(record, dict) else {}
    bad = [k for k in sorted(STOP_KEYS) if not isinstance(fields.get(k), bool if k == "steady" else (int, float))]
    if bad:
        raise ValueError(f"{path}: expected {', '.join(bad)} (numbers; steady true or false), as "
                         f"workflow/auto_cycles.py writes them, found {record!r}")
    final = int(meta.get("final_step") or 0)
    if record.get("final_step") != final or held_steps(stage_dir) > final:
        return None
    return record


def dump_frames(stage_dir):
    """{step: [paths]} of the frames in the stage's dumps/ (atoms.<step>.<ext>,
    contacts.<step>.txt, ...)."""
    frames = {}
    ddir = os.path.join(stage_dir, "dumps")
    for name in sorted(os.listdir(ddir)) if os.path.isdir(ddir) else []:
        m = re.fullmatch(r"[A-Za-z_]+\.(\d+)\..+", name)
        if m:
            frames.setdefault(int(m.group(1)), []).append(os.path.join(ddir, name))
    return frames


def window_start(steps, first_frame):
    """The newest of the restart steps from which a resume rewrites every frame (a
    resumed run rewrites the frames from its restart on, and only those): the newest
    at or before the first frame, None if there is none."""
    return max((s for s in steps if s <= first_frame), default=None)


def prune_restarts(stage_dir, keep=2, running=False):
    """Keep the newest intermediate restarts (final.restart stays). While running, keep
    also the one a resume must start from if the frames dumped so far are lost with the
    machine (the start of the NV sample window of a flow; workflow/pack_state.py packs
    it)."""
    rdir = os.path.join(stage_dir, "restart")
    if not os.path.isdir(rdir):
        return
    found = sorted((int(m.group(1)), n) for n in os.listdir(rdir)
                   if (m := re.fullmatch(r"state\.(\d+)\.restart", n)))
    protect = None
    if running and found[:-keep]:  # list the dumps only when something is to be pruned
        frames = dump_frames(stage_dir)
        protect = window_start([s for s, _ in found], min(frames)) if frames else None
    for step, name in found[:-keep]:
        if step != protect:
            os.remove(os.path.join(rdir, name))
