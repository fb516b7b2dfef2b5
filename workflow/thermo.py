"""Thermo rows of the decks' LIGGGHTS logs (decks/lib/monitor.lig: step, time, ke_pp,
vx_mean, ovmax, atoms), shared by the scripts and the smoke tests."""
import re

HEADER = re.compile(r"^\s*Step\s+time\s+ke_pp")


def thermo_rows(log_path):
    """Every thermo row of a log as a list of floats (all runs in it, in order)."""
    rows, on = [], False
    with open(log_path) as fh:
        for line in fh:
            if HEADER.match(line):
                on = True
                continue
            if on:
                try:
                    rows.append([float(x) for x in line.split()])
                except ValueError:
                    on = False
    return rows
