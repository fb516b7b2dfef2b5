"""vibrochute's workflow library: what the command-line scripts in workflow/ share.

    layout     where decks, scenes and presets are; stage and mode names
    decks      the decks' own defaults and checks (check-only runs of LIGGGHTS)
    params     scene and preset files, the workflow's checks, derived values
    liggghts   the one LIGGGHTS/LAMMPS runner (progress line, VC-META, VC-ERROR)
    thermo     the decks' thermo rows (decks/lib/monitor.lig)
    stagedir   a stage folder: restarts, dumps, identity, flow extension
    record     meta.json of a running and of a finished stage
    warm_start FLOW_INIT velocity profiles
    energy     the energy budget of a stage (energy_budget.py)
    stats      trend test and block standard error
    profiles   reading and comparing profiles.csv (compare_profiles.py)
    casedata   a stage folder's outputs as values with SEs, and the comparisons findings use
    findings   the study's findings as tests of a sweep (findings.py)
    reproduction the campaign report (reproduction.py)
    accuracy_report the speed-against-error report (bench_accuracy.py)
    files      atomic writes, JSON

The scripts in workflow/ import it as `vibrochute` (Python puts a script's own folder
on sys.path); tests set PYTHONPATH=workflow once (tests/CMakeLists.txt).
"""
