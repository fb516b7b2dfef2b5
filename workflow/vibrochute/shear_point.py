"""One point of the master-curve campaign (workflow/master_curve.py): its folder, the
analysis of its stress and profile files (means with blocking standard errors, the
homogeneity of the shear) and its result.json, from what decks/in.shear.lammps printed."""
import json
import math
import os

import numpy as np

from vibrochute.files import write_atomic
from vibrochute.stats import blocking

# Study's particles (SPEC.md 1): d = 1, rho_p = 6/pi, so sqrt(rho_p d^3 / kn) scales rates.
RHO_P = 6 / math.pi


def point_dir(out, phi, rate):
    return os.path.join(out, f"phi{phi:.4f}-rate{rate:g}")


MIN_SAMPLES = 16  # stress samples after the transient, at the least


def blocked(values):
    """Mean and blocking-analysis SE of a sample series, and whether SE(L) levelled off."""
    b = blocking([float(x) for x in values])
    return float(np.mean(values)), b.se, b.plateau


def analyse(stress_path, transient):
    rows = []
    with open(stress_path) as fh:
        for n, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if len(fields) != 4:
                raise SystemExit(f"master_curve: {stress_path}:{n}: expected 4 columns "
                                 f"(step strain P tau), found {len(fields)}")
            rows.append([float(x) for x in fields[1:]])
    data = np.array(rows)
    if data.size == 0:
        raise SystemExit(f"master_curve: {stress_path}: no stress samples")
    kept = data[data[:, 0] >= transient]
    if len(kept) < MIN_SAMPLES:
        raise SystemExit(f"master_curve: {stress_path}: {len(kept)} samples after strain "
                         f"{transient}, expected at least {MIN_SAMPLES} (longer --strain?)")
    out = {"samples": int(len(kept)), "strain_sampled": float(kept[-1, 0] - kept[0, 0])}
    for name, series in (("P", kept[:, 1]), ("tau", kept[:, 2]), ("mu", kept[:, 2] / kept[:, 1])):
        out[name], out[name + "_se"], out[name + "_plateau"] = blocked(series)
    return out


# Homogeneity of the shear (decks/in.shear.lammps, profile.txt): on 2197 spheres
# (docs/measured/master-curve.md) the clustered, shear-banded points at phi = 0.50 have a
# density CV of 0.10-0.12 across 2 d layers, those from phi = 0.56 up 0.06 or less.
# Points past the limit are left out of the fit. R^2 of a straight u_x(y) is reported
# only: slow dense shear slips intermittently and bends single profiles without a band.
MAX_DENSITY_CV = 0.08


def analyse_profile(path, shear_start, dt, rate, transient):
    """Mean over the profiles after the transient of the layers' number-density coefficient
    of variation and of R^2 of a straight line through u_x(y)."""
    snapshots, step, rows = [], None, []
    with open(path) as fh:
        for n, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if len(fields) == 3:
                if step is not None:
                    snapshots.append((step, np.array(rows)))
                step, rows = int(fields[0]), []
            elif len(fields) == 5 and step is not None:
                rows.append([float(x) for x in fields[1:]])
            else:
                raise SystemExit(f"master_curve: {path}:{n}: expected 'step chunks count' or "
                                 f"'chunk y count vx density', found {len(fields)} columns")
    if step is not None:
        snapshots.append((step, np.array(rows)))
    cv, r2 = [], []
    for step, layer in snapshots:
        if (step - shear_start) * dt * rate < transient + 0.5 or len(layer) < 3:
            continue
        y, vx, rho = layer[:, 0], layer[:, 2], layer[:, 3]
        fit = np.polyval(np.polyfit(y, vx, 1), y)
        cv.append(rho.std() / rho.mean())
        r2.append(1 - np.var(vx - fit) / np.var(vx) if np.var(vx) > 0 else 0.0)
    if not cv:
        return {"density_cv": None, "profile_r2": None, "homogeneous": None}
    density_cv, profile_r2 = float(np.mean(cv)), float(np.mean(r2))
    return {"density_cv": density_cv, "profile_r2": profile_r2,
            "homogeneous": density_cv <= MAX_DENSITY_CV}


def shear_total(meta):
    """Steps of a shear point (compression, then shear), once the deck printed both."""
    if "compress_steps" in meta and "shear_steps" in meta:
        return int(meta["compress_steps"]) + int(meta["shear_steps"])
    return None


def printed_meta(log_path):
    """The VC-META values a point's LAMMPS log holds (None without a log)."""
    if not os.path.exists(log_path):
        return None
    out = {}
    with open(log_path, errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) >= 3 and parts[0] == "VC-META":
                out[parts[1]] = parts[2]
    return out if "compress_steps" in out else None


def point_result(a, d, identity, phi, rate, meta):
    """result.json of a point from its stress and profile files and the deck's VC-META."""
    stats = analyse(os.path.join(d, "stress.txt"), a.transient)
    stats.update(analyse_profile(os.path.join(d, "profile.txt"), int(meta["compress_steps"]),
                                 float(meta["dt"]), rate, a.transient))
    kn = float(meta["kn"])
    scale = math.sqrt(RHO_P * float(meta["diameter"]) ** 3 / kn)
    result = {"identity": identity, "phi": float(meta["final_vfrac"]), "rate": rate, "kn": kn,
              "natoms": int(float(meta["natoms"])), **stats,
              "P_hat": stats["P"] * float(meta["diameter"]) / kn, "P_hat_se": stats["P_se"] * float(meta["diameter"]) / kn,
              "g_hat": rate * scale}
    write_atomic(os.path.join(d, "result.json"), json.dumps(result, indent=2, sort_keys=True) + "\n")
    return result
