"""Fabricated inputs shared by tests in more than one folder (on PYTHONPATH through
tests/CMakeLists.txt)."""
import csv
import json
import os


def scaled_profiles(path, out, factor):
    """A copy of a profiles.csv with u_x multiplied by factor, all else as it was: a run
    that is exactly factor times faster (out may be path)."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for r in rows:
            r["ux"] = repr(float(r["ux"]) * factor)
            w.writerow(r)


BINS = 12  # depth bins of a fabricated stage; its surface is the top one
LOG = "Loop time of 36.0 on 1 procs for 1000 steps with 2000 atoms\n"


def write_csv(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def finished_stage(d, nphase, speed, bvf=0.567, bvf_plateau=None):
    """A finished, post-processed stage whose velocities at phase bin k are speed(k) and
    whose BVF is bvf at every phase (its BVF_plateau column bvf_plateau, none when None)."""
    os.makedirs(d)
    vibrated = nphase > 1
    meta = {"stage": "vibrate" if vibrated else "flow", "status": "done", "final_step": 2000000, "dt": 1e-4,
            "base_top": 4.0, "params": {"dt_max": "1e-4", "freq": "10", "nphase": str(nphase)},
            "derived": {"kn": 2e5, "diameter": 1.0, "particle_mass": 1.0}}
    if vibrated:
        meta["vibration"] = {"period_steps": 1000}
    with open(os.path.join(d, "meta.json"), "w") as fh:
        json.dump(meta, fh)
    for name, text in (("done", ""), ("log.lammps", LOG)):
        with open(os.path.join(d, name), "w") as fh:
            fh.write(text)
    with open(os.path.join(d, "steady.json" if vibrated else "flow-check.json"), "w") as fh:
        json.dump({"steady": True, "from_first_time": 0.0, "window": [0, 200], "thermo": {}}, fh)
    with open(os.path.join(d, "profiles.json"), "w") as fh:
        json.dump({"first_step": 0, "last_step": 2000000}, fh)
    phases = [k / nphase for k in range(nphase)]
    plateau = {} if bvf_plateau is None else {"BVF_plateau": bvf_plateau}
    write_csv(os.path.join(d, "bulk.csv"), [
        {"phase_bin": k, "phase": p, "BNS": 40.0, "BNS_se": 0.5, "BVF": bvf, "BVF_se": 1e-4, "surface": BINS,
         "u_surface": 4.0 * speed(k), "u_surface_se": 0.01, **plateau} for k, p in enumerate(phases)])
    write_csv(os.path.join(d, "profiles.csv"), [
        {"phase_bin": k, "phase": p, "z_lo": j, "z_mid": j + 0.5, "z_hi": j + 1, "phi": 0.57, "rho": 0.6,
         "ux": (j + 1) * 0.25 * speed(k), "ux_se": 0.002, "s_zz": 20.0 - j, "s_zz_se": 0.1}
        for k, p in enumerate(phases) for j in range(BINS + 1)])
