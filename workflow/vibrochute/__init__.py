"""vibrochute's workflow library: what the command-line scripts in workflow/ share. The
scripts parse their options and call in here; each module has one job.

Running stages
    layout           where decks, scenes and presets are; stage and mode names
    params           scene and preset files, the workflow's checks, derived values
    decks            the decks' own defaults and checks (check-only runs of LIGGGHTS)
    liggghts         the one LIGGGHTS/LAMMPS runner (progress line, VC-META, VC-ERROR)
    stage            one LIGGGHTS stage: validate, (re)start, monitor, record (stage.py)
    stagedir         a stage folder: restarts, dumps, identity, flow extension
    record           meta.json of a running and of a finished stage
    warm_start       FLOW_INIT velocity profiles
    state_pack       what a stage needs to resume elsewhere (pack_state.py)

Judging a stage
    thermo           the decks' thermo rows (decks/lib/monitor.lig)
    stats            trend test and block standard error
    flow_criterion   the thermo part of the steady-flow criterion (flow_check.py)
    flow_history     the flow history report of a flow stage (flow_history.py)
    window_scatter   window-to-window scatter of a steady flow's means (window_scatter.py)
    energy           the energy budget of a stage (energy_budget.py)
    stage_report     what a finished stage says about its start, cost and steadiness
    steady_test      chutepost steady as the pipeline asks it of a vibrated case
    rejudge          a finished case judged again on its kept bulk series (rejudge_steady.py)

The study's analysis
    profiles         reading and comparing profiles.csv (compare_profiles.py)
    casedata         a stage folder's outputs as values with SEs, and the comparisons findings use
    findings         the study's findings as tests of a sweep (findings.py)
    master_law       SPEC.md 7's scaling and master curve, for floats and arrays
    master_fit       the master curve's constants fitted (master_curve.py)
    master_report    the master-curve campaign's reports
    shear_point      one point of the master-curve campaign
    reproduction     the campaign report (reproduction.py)

Speed against error
    preset_rule      when an accuracy preset is valid for a case
    preset_compare   the presets against the reference on a campaign's cases (preset_table.py)
    common_window    a preset's case and the reference's over the t0 both sampled (preset table)
    fast_path        the validated fast path of a campaign and its cost
    accuracy_bench   the smoke-scene benchmark's cases and measurements (bench_accuracy.py)
    accuracy_report  its report

    files            atomic writes, JSON

The scripts in workflow/ import it as `vibrochute` (Python puts a script's own folder
on sys.path); tests set PYTHONPATH=workflow once (tests/CMakeLists.txt).
"""
