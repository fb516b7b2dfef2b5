"""Energy budget of a flow or vibrate stage, from the decks' every-step integrals.

decks/lib/energy.lig writes to energy.txt, per window of steps (a period when vibrated,
1 t0 without vibration), the mean powers of gravity, of the base and of all contact
forces on the flow particles, and their kinetic energy at the window's end. Per window
(the first of a stage, and one cut by a restart, have no start value and are left out):

    injected   = (P_gravity + P_base) T
    dissipated = (P_base - P_contact) T        (damping, sliding, spring energy change)
    residual   = K(end) - K(start) - (P_gravity + P_contact) T

The residual is energy that the time integration creates (> 0) or destroys: the
dynamics conserve the budget exactly, the integrator to its truncation error. Over
a steady stretch K returns to itself, so injected = dissipated up to that residual.
Writes DIR/energy.json (summary and per-window table) and prints the verdict:
balanced when |sum residual| <= tolerance * sum injected over the windows used.

    energy_budget.py DIR [--from T0] [--tolerance 0.002] [--check]
"""
import argparse
import glob
import json
import math
import os
import sys

from .files import write_atomic


def read_table(path):
    """{step: [values]} of a fix ave/time file; later files override earlier ones."""
    rows = {}
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            parts = line.split()
            try:
                rows[int(parts[0])] = [float(x) for x in parts[1:]]
            except ValueError:
                raise SystemExit(f"energy_budget: {path}:{lineno}: expected 'step value ...', found {line.strip()!r}")
    return rows


def pieces(stage_dir, name):
    """The file of every attempt, oldest first (stage.py keeps name.1, name.2, ...)."""
    older = sorted(glob.glob(os.path.join(stage_dir, name + ".*")), key=lambda p: int(p.rsplit(".", 1)[1]))
    current = os.path.join(stage_dir, name)
    return older + ([current] if os.path.exists(current) else [])


def stage_dt(stage_dir):
    with open(os.path.join(stage_dir, "meta.json")) as fh:
        meta = json.load(fh)
    vib = meta.get("vibration") or {}
    dt = vib.get("dt", meta.get("dt"))
    if dt is None:
        raise SystemExit(f"energy_budget: {stage_dir}/meta.json has no dt (has the stage finished?)")
    return float(dt)


def windows(stage_dir, dt):
    rows = {}
    for p in pieces(stage_dir, "energy.txt"):
        rows.update(read_table(p))
    if not rows:
        raise SystemExit(f"energy_budget: no energy.txt in {stage_dir} (a stage run with energy off?)")
    steps = sorted(rows)
    every = min(b - a for a, b in zip(steps, steps[1:])) if len(steps) > 1 else None
    out = []
    for end in steps:
        start = end - every if every else None
        if start not in rows:
            continue
        pg, pb, pc, k1 = rows[end]
        k0 = rows[start][3]
        t = every * dt
        out.append({"step": end, "time": end * dt, "window": t, "injected": (pg + pb) * t,
                    "gravity": pg * t, "base": pb * t, "dissipated": (pb - pc) * t,
                    "dK": k1 - k0, "residual": k1 - k0 - (pg + pc) * t})
    return out


def summarise(rows, from_time=None):
    used = [r for r in rows if from_time is None or r["time"] - r["window"] >= from_time - 1e-9]
    if not used:
        raise SystemExit("energy_budget: no complete window after --from")
    tot = {k: sum(r[k] for r in used) for k in ("injected", "gravity", "base", "dissipated", "dK", "residual")}
    inj = tot["injected"]
    worst = max(abs(r["residual"]) / abs(r["injected"]) for r in used if r["injected"] != 0)
    # scatter of injected - dissipated per window, for the steady balance's standard error
    gap = [(r["injected"] - r["dissipated"]) / (inj / len(used)) for r in used]
    mean_gap = sum(gap) / len(gap)
    se_gap = (math.sqrt(sum((g - mean_gap) ** 2 for g in gap) / (len(gap) - 1) / len(gap))
              if len(gap) > 1 else float("nan"))
    return {"windows": len(used), "time": sum(r["window"] for r in used), "totals": tot,
            "relative_residual": tot["residual"] / inj, "worst_window_residual": worst,
            "injected_minus_dissipated": {"relative": (inj - tot["dissipated"]) / inj, "se": se_gap}}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", help="stage directory (flow or vibrate)")
    p.add_argument("--from", dest="from_time", type=float, help="use windows from this time, t0")
    p.add_argument("--tolerance", type=float, default=2e-3,
                   help="largest |sum residual| / sum injected called balanced")
    p.add_argument("--check", action="store_true", help="exit 1 when not balanced")
    a = p.parse_args(argv)
    rows = windows(a.dir, stage_dt(a.dir))
    s = summarise(rows, a.from_time)
    s["tolerance"] = a.tolerance
    s["balanced"] = abs(s["relative_residual"]) <= a.tolerance
    s["from_time"] = a.from_time
    s["per_window"] = rows
    write_atomic(os.path.join(a.dir, "energy.json"), json.dumps(s, indent=1) + "\n")
    g = s["injected_minus_dissipated"]
    print(f"energy budget of {a.dir}: {s['windows']} windows, {s['time']:.4g} t0; injected "
          f"{s['totals']['injected']:.6g} (base {s['totals']['base']:.4g}), dissipated {s['totals']['dissipated']:.6g}, "
          f"kinetic energy change {s['totals']['dK']:.4g}; integration residual {100 * s['relative_residual']:+.4f} % "
          f"of the injected energy (worst window {100 * s['worst_window_residual']:.3f} %); injected - dissipated "
          f"{100 * g['relative']:+.2f} ± {100 * g['se']:.2f} %: "
          + ("balanced" if s["balanced"] else "NOT balanced") + f" (tolerance {100 * a.tolerance:g} %)")
    return 0 if s["balanced"] or not a.check else 1


if __name__ == "__main__":
    sys.exit(main())
