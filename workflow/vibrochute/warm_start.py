"""Warm starts of an NV flow stage (FLOW_INIT): the downslope velocity u_x(z) given to
the flow particles of the settled bed before the first step, as a LIGGGHTS atom-style
formula in z (decks/in.flow, `velocity flow set v_warm NULL NULL`). The bed then dilates
and relaxes on its own; only u_x is set (u_y, u_z stay as the settled bed had them).

- bagnold: u_x = u_s (1 - (1 - zeta/H)^(3/2)), zeta = z - base_top clipped to [0, H],
  H the settled bed's height (bed_top - base_top + radius). u_s from flow_init_us, or
  estimated from the steady inertial rheology: with I and phi constant through the
  depth, P = phi rho_p g cos(theta) (H_s - zeta) and gammadot = I sqrt(P / rho_p) / d
  integrate to u_s = (2/3) I sqrt(phi g cos(theta) / d^2) H_s^(3/2), H_s the height the
  bed dilates to (n_flow v_p / (Lx Ly phi)); I = flow_init_I, phi = flow_init_phi.
- a profiles.csv of an earlier run (same angle; any scene): its phase-averaged u_x(z_mid),
  depth rescaled by the ratio of the two beds' heights, interpolated piecewise linearly.

LIGGGHTS' variables have no min(), max() or tables: a clip is written with abs() and
a piecewise-linear profile as a sum of ramps r(x) = (x + |x|) / 2.
"""
import csv
import math
import os

from .layout import ROOT


class WarmStartError(ValueError):
    pass


def ramp(x):
    return f"(0.5*(({x})+abs({x})))"


def clip(x, lo, hi):
    """min(max(x, lo), hi) from abs() alone."""
    above = f"({lo!r}+{ramp(f'({x})-({lo!r})')})"
    return f"({hi!r}-{ramp(f'({hi!r})-{above}')})"


def bed_height(params, scene_info):
    """Settled bed height above the base top (the highest centre plus a radius)."""
    if "bed_top" not in scene_info:
        raise WarmStartError("the bed stage's meta.json has no scene_info.bed_top: rebuild the bed")
    radius = 0.5 * float(params.get("diameter", 1.0))
    return float(scene_info["bed_top"]) + radius - float(params.get("base_top", 4.0))


def steady_height(params, phi):
    d = float(params.get("diameter", 1.0))
    volume = float(params["n_flow"]) * math.pi / 6 * d ** 3
    return volume / (float(params["Lx"]) * float(params["Ly"]) * phi)


def estimated_surface_velocity(params):
    """u_s of a steady Bagnold flow with the scene's measured I and phi (module doc)."""
    if "flow_init_I" not in params or "flow_init_phi" not in params:
        raise WarmStartError("FLOW_INIT=bagnold needs FLOW_US (the surface velocity) on a scene "
                             "without a measured steady rheology (flow_init_I, flow_init_phi)")
    I, phi = float(params["flow_init_I"]), float(params["flow_init_phi"])
    cos_t = math.cos(math.radians(float(params["theta"])))
    d = float(params.get("diameter", 1.0))
    return 2.0 / 3.0 * I * math.sqrt(phi * cos_t) * steady_height(params, phi) ** 1.5 / d


def bagnold_formula(params, scene_info):
    """(formula, record) of the Bagnold start."""
    H = bed_height(params, scene_info)
    us = (float(params["flow_init_us"]) if params.get("flow_init_us") not in (None, "", "auto")
          else estimated_surface_velocity(params))
    zeta = clip(f"z-{float(params.get('base_top', 4.0))!r}", 0.0, H)
    formula = f"{us!r}*(1.0-(1.0-{zeta}/{H!r})^1.5)"
    return formula, {"kind": "bagnold", "u_s": us, "H": H}


def read_profile(path):
    """(z_mid, ux, phi) of the first phase bin of a profiles.csv."""
    try:
        with open(path) as fh:
            rows = list(csv.DictReader(fh))
    except OSError as exc:
        raise WarmStartError(f"FLOW_INIT={path}: cannot read it ({exc.strerror})")
    need = {"phase_bin", "z_mid", "ux", "phi"}
    if not rows or not need <= set(rows[0]):
        raise WarmStartError(f"FLOW_INIT={path}: expected a chutepost profiles.csv with columns "
                             f"{', '.join(sorted(need))}")
    out = []
    for lineno, r in enumerate(rows, 2):
        if r["phase_bin"] != rows[0]["phase_bin"]:
            continue
        try:
            z, u, phi = float(r["z_mid"]), float(r["ux"]), float(r["phi"])
        except ValueError:
            raise WarmStartError(f"{path}:{lineno}: expected numbers in z_mid, ux, phi")
        if math.isfinite(u) and math.isfinite(phi):
            out.append((z, u, phi))
    if len(out) < 3:
        raise WarmStartError(f"FLOW_INIT={path}: fewer than 3 depth bins with a velocity")
    return out


def profile_surface(rows):
    """Height of that bed: where phi falls below half its bulk (median) value."""
    bulk = sorted(p for _, _, p in rows)[len(rows) // 2]
    top = max(z for z, _, p in rows if p >= 0.5 * bulk)
    return top + 0.5


def start_kind(flow_init):
    """rest, bagnold or profile (a flow_init naming a profiles.csv)."""
    return "rest" if flow_init in (None, "", "rest") else "bagnold" if flow_init == "bagnold" else "profile"


def profile_formula(path, params, scene_info):
    """(formula, record) of a start from an earlier run's u_x(z), depth rescaled."""
    found = path
    if not os.path.isabs(path) and not os.path.exists(path):
        found = os.path.join(ROOT, path)  # a scene's default names a file of the checkout
    rows = read_profile(found)
    H, H_from = bed_height(params, scene_info), profile_surface(rows)
    scale = H / H_from
    base = float(params.get("base_top", 4.0))
    knots = [(base + z * scale, u) for z, u, _ in rows]
    # u(z) = u_0 + sum_k (slope_k - slope_{k-1}) r(z - z_k): linear between knots,
    # constant outside them
    z0, u0 = knots[0]
    terms, slope_before = [f"{u0!r}"], 0.0
    for (za, ua), (zb, ub) in zip(knots, knots[1:]):
        slope = (ub - ua) / (zb - za)
        terms.append(f"{slope - slope_before!r}*{ramp(f'z-{za!r}')}")
        slope_before = slope
    terms.append(f"{-slope_before!r}*{ramp(f'z-{knots[-1][0]!r}')}")
    return "+".join(terms).replace("+-", "-"), {"kind": "profile", "file": path, "H": H,
                                                "H_profile": H_from, "depth_scale": scale}


def warm_start(params, scene_info):
    """(formula, record) for params['flow_init'], or (None, None) for a start from rest."""
    kind = start_kind(params.get("flow_init"))
    if kind == "rest":
        return None, None
    if kind == "bagnold":
        return bagnold_formula(params, scene_info)
    return profile_formula(params["flow_init"], params, scene_info)
