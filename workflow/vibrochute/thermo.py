"""Thermo rows of the decks' LIGGGHTS logs (decks/lib/monitor.lig: step, time, ke_pp,
vx_mean, ovmax, atoms), shared by the scripts and the smoke tests."""
import glob
import os
from collections import namedtuple

from .liggghts import LIGGGHTS_THERMO, LOOP_LINE

# A stage's runs summed: loop seconds, atom-steps, steps, core-seconds (loop time x ranks)
LoopTotals = namedtuple("LoopTotals", "wall atom_steps steps core_s")


def thermo_rows(log_path):
    """Every thermo row of a log as a list of floats (all runs in it, in order)."""
    rows, on = [], False
    with open(log_path) as fh:
        for line in fh:
            if LIGGGHTS_THERMO.header.match(line):
                on = True
                continue
            if on:
                try:
                    rows.append([float(x) for x in line.split()])
                except ValueError:
                    on = False
    return rows


def stage_logs(stage_dir):
    """The stage's logs, oldest first: every kept attempt (log.lammps.1, .2, ...) and the
    current log.lammps."""
    kept = sorted((p for p in glob.glob(os.path.join(stage_dir, "log.lammps.*"))
                   if p.rsplit(".", 1)[1].isdigit()), key=lambda p: int(p.rsplit(".", 1)[1]))
    return [p for p in kept + [os.path.join(stage_dir, "log.lammps")] if os.path.exists(p)]


def stage_thermo(stage_dir, until=None):
    """(time, ke_pp, vx_mean) rows of every log of the stage by step, a later attempt
    winning where two cover the same step; up to `until` t0 when given."""
    rows = {}
    for log in stage_logs(stage_dir):
        rows.update({int(f[0]): (f[1], f[2], f[3]) for f in thermo_rows(log) if len(f) >= 4})
    return [rows[k] for k in sorted(rows) if until is None or rows[k][0] <= until]


def loop_totals(stage_dir):
    """LoopTotals of every run of every log of the stage: LIGGGHTS' loop lines `Loop time
    of T on P procs for N steps with M atoms`, summed (a resumed stage's meta.json holds
    its last attempt only; steps replayed after an interruption count again)."""
    wall = atom_steps = steps = core_s = 0.0
    for log in stage_logs(stage_dir):
        with open(log, errors="replace") as fh:
            for line in fh:
                m = LOOP_LINE.match(line)
                if m:
                    wall += float(m.group(1))
                    core_s += float(m.group(1)) * int(m.group(2))
                    steps += float(m.group(3))
                    atom_steps += float(m.group(3)) * float(m.group(4))
    return LoopTotals(wall, atom_steps, steps, core_s)
