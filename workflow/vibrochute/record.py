"""meta.json of a stage: every parameter actually used and what the deck printed
(VC-META), so that post-processing and later stages need nothing else."""
import math
import os

from .files import load_json
from .params import BadParameter, as_number, contact_time, number, phase_locking

# Lists the decks print (VC-META NAME word word ...): the dumps' columns and keywords,
# defined once in decks/lib (dumps.lig, monitor.lig, boundary_mesh.lig).
PRINTED_LISTS = ("atom_columns", "contact_keywords", "wall_contact_keywords")
NOT_DERIVED = ("loop_time_s", "atom_steps_per_s") + PRINTED_LISTS

def vibration_record(params, printed):
    """meta.json's vibration block from what the deck printed (VC-META): dt, steps per
    phase and period, amplitude and the base check of the first step. The values asked
    for (phase_locking, A = Gamma g / (2 pi f)^2) must agree with them: a deck that did
    something else than was asked is an error, not a footnote."""
    needed = ("dt", "phase_steps", "period_steps", "amplitude")
    missing = [k for k in needed if k not in printed]
    if missing:
        raise BadParameter(f"the deck did not print VC-META {', '.join(missing)}")
    dt, phase_steps, period_steps = phase_locking(params)
    freq, gamma = number(params, "freq"), number(params, "Gamma")
    asked = {"dt": dt, "phase_steps": phase_steps, "period_steps": period_steps,
             "amplitude": gamma / (2 * math.pi * freq) ** 2}
    record = {k: as_number(printed[k]) for k in needed}
    for k in needed:
        if not math.isclose(float(record[k]), asked[k], rel_tol=1e-12, abs_tol=1e-300):
            raise BadParameter(f"the deck ran with {k}={printed[k]}, asked for {asked[k]!r}")
    record.update({
        "freq": freq, "Gamma": gamma, "nphase": number(params, "nphase", int),
        "cycles": number(params, "cycles", int), "start_step": 0,
        "displacement": "A sin(2 pi f (t - t_v)), t_v at the stage's step 0",
    })
    if "dump_cycles" in printed:  # every dump_cycles-th cycle is dumped (frame budget)
        record["dump_cycles"] = as_number(printed["dump_cycles"])
    if "base_check_error" in printed:  # mode particles: the deck's check of the first step
        record["base_check"] = {"step": as_number(printed.get("base_check_step")),
                                "error_d": float(printed["base_check_error"])}
    return record


def running_record(stage, params, old_meta, extending):
    """meta.json while a stage runs (written first, so that an interrupted stage still
    knows what it was running); None when the stage is done and not being continued."""
    if old_meta.get("status") == "done" and not extending:
        return None
    running = {"stage": stage, "status": "running", "params": params}
    extended_from = extension_history(old_meta, extending)
    if extended_from:
        running["extended_from"] = extended_from
    # final.restart stays the state a continued flow goes on from (own_restarts), also
    # when the continuation was interrupted and is resumed (its running record has it)
    if extending or old_meta.get("status") == "running":
        if old_meta.get("final_step") is not None:
            running["final_step"] = old_meta["final_step"]
    return running


def printed_record(run, params, printed, upstream, warm_record, running):
    """meta.json of a running stage once its deck has printed what reading its dumps needs
    (dt, the dumps' columns, the vibration's clock): the finished record's fields, so that
    chutepost can post-process the frames dumped so far, with status running and the
    final step of `running` (running_record's: a continued flow's final.restart)."""
    meta = done_record(run, params, printed, upstream, warm_record, running.get("extended_from"))
    meta.update({"status": "running", "final_step": running.get("final_step")})
    return meta


def extension_history(old_meta, extending):
    """The flow times a continued flow stage ran to before (their NV dumps set aside)."""
    extended_from = list(old_meta.get("extended_from") or [])
    if extending:
        extended_from.append(old_meta["params"]["flow_time"])
    return extended_from


def done_record(run, params, printed, upstream, warm_record, extended_from):
    """meta.json of a finished stage. `run` holds stage, scene, accuracy, launcher;
    `printed` is what the deck printed (VC-META) plus the loop's throughput."""
    stage, mode = run["stage"], params.get("mode", "particles")
    meta = {
        "stage": stage, "status": "done", "scene": run["scene"], "accuracy": run["accuracy"],
        "mode": mode, "params": params, "upstream": os.path.abspath(upstream) if upstream else None,
        "launcher": run["launcher"],
        "derived": {k: as_number(v) for k, v in printed.items() if k not in NOT_DERIVED},
        "throughput": {k: printed[k] for k in ("loop_time_s", "atom_steps_per_s") if k in printed},
        "contact_time": contact_time(params),
        "particle_mass": number(params, "density") * math.pi / 6 * number(params, "diameter") ** 3,
        "mass_convention": "m = rho_p pi d^3 / 6; default rho_p = 6/pi gives m = 1 (SPEC.md 1)",
        "base_top": number(params, "base_top"),
        "flow_type": 1 if mode == "mesh" else 2,
        "base_type": 2 if mode == "mesh" else 1,
    }
    meta.update({k: printed[k].split() for k in PRINTED_LISTS if k in printed})
    if mode != "mesh":
        meta["wall_contact_keywords"] = None
    if stage == "vibrate":
        meta["vibration"] = vibration_record(params, printed)
    meta["scene_info"] = scene_info(upstream, printed)
    if extended_from:
        meta["extended_from"] = extended_from
    if warm_record:
        meta["warm_start"] = warm_record
    meta["box"] = {"Lx": number(params, "Lx"), "Ly": number(params, "Ly"),
                   "zlo": number(params, "zlo")}
    meta["density"] = number(params, "density")
    if "dt" in printed:
        meta["dt"] = float(printed["dt"])
    if stage in ("flow", "vibrate"):
        theta = number(params, "theta")
        meta["theta"] = theta
        meta["gravity"] = [math.sin(math.radians(theta)), 0.0, -math.cos(math.radians(theta))]
    # the step of final.restart, as the deck printed it (a stage asked for fewer steps
    # than it already ran ends where it was)
    if stage in ("flow", "vibrate") and "final_step" in printed:
        meta["final_step"] = int(float(printed["final_step"]))
    else:
        meta["final_step"] = None
    return meta


def scene_info(upstream, printed):
    """Facts about the scene found by earlier stages (base and bed particle counts, base
    heights), carried down the chain so that every stage's meta.json is complete."""
    upstream_meta = load_json(os.path.join(upstream, "meta.json")) if upstream else None
    info = dict(upstream_meta.get("scene_info", {})) if upstream_meta else {}
    for key in ("n_base", "base_zmax", "base_zmean", "n_flow", "bed_top"):
        if key in printed:
            info[key] = float(printed[key])
    return info
