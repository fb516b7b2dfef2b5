"""vibrochute's workflow library: what the command-line scripts in workflow/ share.

    params     scene and preset files, the study's defaults, parameter checks
    liggghts   the one LIGGGHTS/LAMMPS runner (progress line, VC-META, VC-ERROR)
    thermo     the decks' thermo rows (decks/lib/monitor.lig)
    stagedir   a stage folder: restarts, dumps, identity, flow extension
    record     meta.json of a finished stage
    warm_start FLOW_INIT velocity profiles
    energy     the energy budget of a stage (energy_budget.py)
    stats      trend test and block standard error
    files      atomic writes, JSON

The scripts in workflow/ import it as `vibrochute` (Python puts a script's own folder
on sys.path); tests set PYTHONPATH=workflow once (tests/CMakeLists.txt).
"""
