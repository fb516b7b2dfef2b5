"""What workflow/pack_state.py packs of a stage so that it resumes elsewhere: the stage's
meta.json, logs and the restart it resumes from (the newest one at or before its first
dumped frame, or with --with-dumps the newest with the frames before it), a CYCLES=auto
case's bulk series cut at that restart, and of every stage upstream what make and
stage.py check (stamps, meta.json, logs, the direct upstream's final.restart); a finished
stage's results in place of its dumps."""
import glob
import os
import subprocess
import sys
import tempfile
import time

from vibrochute.files import load_json
from vibrochute.params import neighbour_of
from vibrochute.stagedir import (BULK_SERIES, STOPPED, auto_in_progress, dump_frames, own_restarts, stage_finished,
                                 window_start)


SETTLE_SECONDS = 10


def neighbour_case(case, vib_from):
    """The folder name of the case a case (fF-GG-nN) started from: vib_from F' (the
    neighbouring frequency, the same phase bins) or F'-nN' (params.neighbour_of)."""
    gamma, nphase = case.split("-")[1:3]
    freq, other_n = neighbour_of(vib_from)
    return f"f{freq}-{gamma}-" + (f"n{other_n}" if other_n else nphase)


def upstream_of(stage_dir):
    """The previous stage's directory: by the layout of workflow/mk/config.mk (thetaT/flow
    <- bed <- base, case/vibrate <- thetaT/flow, or <- the neighbouring case's vibrate
    when it started from one: VIB_FROM, vib_from in its params), which holds in a moved
    tree too; else the one meta.json recorded (a stage run by hand elsewhere)."""
    meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    stage = meta.get("stage") or os.path.basename(stage_dir)
    parent = os.path.dirname(stage_dir)
    case_parent = os.path.dirname(parent)
    vib_from = meta.get("params", {}).get("vib_from", "nv")
    if stage == "vibrate" and neighbour_of(vib_from) is not None:
        vib_upstream = os.path.join(case_parent, neighbour_case(os.path.basename(parent), vib_from), "vibrate")
    else:
        vib_upstream = os.path.join(case_parent, "flow")
    layout = {"vibrate": vib_upstream,
              "flow": os.path.join(os.path.dirname(parent), "bed"),
              "bed": os.path.join(parent, "base")}.get(stage)
    if layout and os.path.exists(os.path.join(layout, "meta.json")):
        return layout
    recorded = meta.get("upstream")
    return recorded if recorded and os.path.isdir(recorded) else None


def auto_case_state(stage_dir, chutepost):
    """The newest restart of a CYCLES=auto case in progress and {series path: text}: its
    bulk series brought up to date from the dumps (chutepost steady, its verdict written
    to a scratch folder: the run's own steady.json stays as the run wrote it), cut at the
    restart's step (the frames after it belong to a trajectory the resume does not
    follow; it dumps them again)."""
    settled = settled_restarts(stage_dir)
    if not settled:
        raise SystemExit(f"pack_state: {stage_dir}: a CYCLES=auto case without a restart")
    step, path = settled[-1]
    series = os.path.join(stage_dir, BULK_SERIES)
    with tempfile.TemporaryDirectory(prefix="pack-steady-") as tmp:
        res = subprocess.run([chutepost, "steady", "--run", stage_dir, "--bulk-series", series,
                              "-o", os.path.join(tmp, "steady.csv")], capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"pack_state: {series}: could not be brought up to date by "
                         f"{chutepost} steady:\n{res.stderr}")
    with open(series) as fh:
        lines = fh.read().splitlines()
    head, rows = lines[:2], [r for r in lines[2:] if int(r.split(",", 1)[0]) <= step]
    missing = sorted(set(f for f in dump_frames(stage_dir) if f <= step)
                     - {int(r.split(",", 1)[0]) for r in rows})
    if missing:
        raise SystemExit(f"pack_state: {series}: the frame of step {missing[0]} is not in it "
                         "after chutepost steady read the dumps (unreadable?); pass --with-dumps "
                         "to pack the frames themselves")
    print(f"pack_state: packing the newest restart (step {step}) and {BULK_SERIES}, the bulk "
          f"series of its {len(rows)} frames up to it (a CYCLES=auto case: judged steady on "
          "its whole history, sampled from the frames it dumps after the resume)", file=sys.stderr)
    return path, {series: "\n".join(head + rows) + "\n"}


def settled_restarts(stage_dir):
    """(step, path) of the stage's restarts, newest last, leaving out one touched in the
    last SETTLE_SECONDS (a running stage may be writing it) unless it is the only one."""
    restarts = own_restarts(stage_dir)
    settled = [(s, r) for s, r in restarts if time.time() - os.path.getmtime(r) > SETTLE_SECONDS]
    return settled or restarts


def finished_state(stage_dir):
    """A finished stage's final.restart: the state the next stages start from (stage.py
    checks it) and a flow extension continues; its periodic restarts are of earlier steps."""
    final = os.path.join(stage_dir, "final.restart")
    if not os.path.exists(final):
        raise SystemExit(f"pack_state: {final}: expected the finished stage's final state (what the "
                         "next stages start from), not found; the stage must be run again to have it")
    frames = dump_frames(stage_dir)
    if frames:
        print(f"pack_state: {stage_dir} is finished: packing its final state and results "
              f"without its {len(frames)} dumped frames (--with-dumps packs them)", file=sys.stderr)
    return final


def restart_and_frames(stage_dir, with_dumps):
    """The restart to pack and the dump frames to pack with it (see the module doc)."""
    finished = (load_json(os.path.join(stage_dir, "meta.json")) or {}).get("status") == "done"
    if finished and not with_dumps:
        return finished_state(stage_dir), []
    settled = settled_restarts(stage_dir)
    if not settled:
        return None, []
    frames = dump_frames(stage_dir)
    step, path = settled[-1]
    before = sorted(f for f in frames if f < step)
    if with_dumps or finished or not before:
        return path, [p for f in before for p in frames[f]] if with_dumps else []
    start = window_start([s for s, _ in settled], min(frames))
    if start is None:
        raise SystemExit(
            f"pack_state: {stage_dir}: frames from step {before[0]} on are dumped before the "
            f"newest restart (step {step}) and no restart at or before step {before[0]} is "
            "left, so a resume from the packed state would miss them; pass --with-dumps to "
            f"pack them ({len(before)} frames)")
    print(f"pack_state: packing the restart of step {start}, not the newest ({step}): frames "
          f"from step {min(frames)} on would be lost otherwise (a resume runs steps "
          f"{start}-{step} again; --with-dumps packs the newest with its frames)", file=sys.stderr)
    return dict(settled)[start], []


def files_to_pack(stage_dir, with_dumps=False, chutepost=None):
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if meta is None:
        raise SystemExit(f"pack_state: {stage_dir}/meta.json: expected a stage directory "
                         "(written when a stage starts), found none")
    files = [os.path.join(stage_dir, "meta.json")]
    files += glob.glob(os.path.join(stage_dir, "log.lammps*"))
    files += glob.glob(os.path.join(stage_dir, "energy.txt*"))
    files += [os.path.join(stage_dir, n) for n in ("done",) if os.path.exists(os.path.join(stage_dir, n))]
    files += glob.glob(os.path.join(stage_dir, "done.*"))
    generated = {}
    if auto_in_progress(stage_dir) and not with_dumps:
        restart, generated = auto_case_state(stage_dir, chutepost)
        files.append(restart)
        # a case stopped at its MAX_TIME stays stopped where it is restored
        files += [p for p in [os.path.join(stage_dir, STOPPED)] if os.path.exists(p)]
    else:
        restart, frames = restart_and_frames(stage_dir, with_dumps)
        files += ([restart] if restart else []) + frames
        if stage_finished(stage_dir, meta) and not with_dumps:
            results, marker = stage_results(stage_dir)
            files += results
            generated.update(marker)
    up, direct = upstream_of(stage_dir), True
    while up:
        for name in ["meta.json"] + (["final.restart"] if direct else []):
            path = os.path.join(up, name)
            if not os.path.exists(path):
                raise SystemExit(f"pack_state: {path}: expected the finished upstream stage's "
                                 f"{name}, not found")
            files.append(path)
        files += glob.glob(os.path.join(up, "done*"))
        # its logs: the reports' costs and histories are read from them
        files += glob.glob(os.path.join(up, "log.lammps*"))
        results, marker = stage_results(up)
        files += results
        generated.update(marker)
        up, direct = upstream_of(up), False
    return files, generated


# What make builds from a finished stage's dumps, which a case needs of its upstream (the
# NV control's profiles, balance and flow curves; a neighbour's, for VIB_FROM) and a
# report of a finished case: they travel in place of the dumps, with the marker
# (dumps/PRUNED.txt, as make prune-dumps leaves) that tells make they cannot be rebuilt.
RESULTS = ("profiles.*", "balance.csv", "bulk.csv", "bulk-cycle.csv", "flowcurve*", "network*", "flow-check*",
           "steady.*", BULK_SERIES)


def stage_results(up):
    """The result files of a finished stage that dumped, and {marker path: text}."""
    frames = dump_frames(up)
    if not frames and not os.path.exists(os.path.join(up, "dumps", "PRUNED.txt")):
        return [], {}
    if not os.path.exists(os.path.join(up, "profiles.csv")):
        raise SystemExit(f"pack_state: {up}/profiles.csv: expected the finished stage's "
                         "profiles (its dumps do not travel): post-process it first (the make "
                         "command of its case, or make RUNS=.. SCENE=.. "
                         f"{os.path.join(up, 'balance.csv')}), then pack")
    results = sorted({f for pattern in RESULTS for f in glob.glob(os.path.join(up, pattern))})
    marker = os.path.join(up, "dumps", "PRUNED.txt")
    if os.path.exists(marker):
        return results + [marker], {}
    text = (f"{len(frames)} frames not packed by workflow/pack_state.py on "
            f"{time.strftime('%Y-%m-%d %H:%M')}; the stage's outputs travelled instead\n")
    return results, {marker: text}
