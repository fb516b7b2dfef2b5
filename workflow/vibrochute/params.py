"""Parameters of a stage: the scene and accuracy-preset files, the study's defaults,
the checks every stage's parameters pass before a step runs, and what is derived from
them (contact time, phase locking, softening)."""
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DECKS = os.path.join(ROOT, "decks")
SCENES = os.path.join(ROOT, "workflow", "scenes")
PRESETS = os.path.join(ROOT, "workflow", "presets")
STAGES = ("base", "bed", "flow", "vibrate")
MODES = ("particles", "mesh")

# Study defaults (SPEC.md 2), used here only for the checks; the decks hold the same
# defaults at their top and remain the authority when run by hand.
DEFAULTS = {
    "diameter": 1.0, "density": 6 / math.pi, "kn": 2e5, "gamman": 50.0, "dt_max": 1e-4,
    "dt_override": 0, "theta": 24.0, "freq": 0.1, "Gamma": 0.5, "nphase": 8,
    "cycles": 20, "mode": "particles", "zlo": -3.0, "base_top": 4.0,
    "Lx": 20.0, "Ly": 10.0, "seed": 15485863,
}

# Parameters that define what a stage directory holds: a second run of the same
# directory with other values would mix two cases, so it is refused.
IDENTITY = {
    "base": ["Lx", "Ly", "zlo", "seed", "density", "kn", "gamman", "mu", "soften"],
    "bed": ["n_flow", "mode", "seed"],
    # flow_time is checked apart: a longer one continues a finished stage (--extend)
    "flow": ["theta", "nv_sample_time", "nv_dump_every", "atom_format",
             "contact_dumps", "kn", "dt_max", "flow_init", "flow_init_us"],
    "vibrate": ["theta", "freq", "Gamma", "nphase", "mode", "atom_format",
                "contact_dumps", "kn", "dt_max", "vib_sample_time", "frame_budget"],
}

# Columns of the dumps the decks write (lib/dumps.lig); chutepost reads these.
ATOM_COLUMNS = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay",
                "omegaz", "fx", "fy", "fz", "radius", "mass"]
CONTACT_KEYWORDS = ["pos", "id", "force", "force_normal", "force_tangential", "delta",
                    "contactPoint"]
WALL_CONTACT_KEYWORDS = ["pos", "vel", "id", "force"]


# Seeds of the particle templates and distributions in decks/in.base and in.bed: LIGGGHTS
# refuses an insertion seed equal to one of them.
TEMPLATE_SEEDS = (15485867, 32452843, 49979687, 86028121)


class BadParameter(Exception):
    pass


def read_vars(folder, kind, name):
    """NAME VALUE lines of folder/name.vars (a scene or an accuracy preset)."""
    path = os.path.join(folder, name + ".vars")
    if not os.path.exists(path):
        known = sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".vars"))
        raise BadParameter(f"unknown {kind} '{name}' (no {path}); known: {', '.join(known)}")
    out = {}
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            if len(parts) != 2:
                raise BadParameter(f"{path}:{lineno}: expected 'NAME VALUE', found '{line}'")
            out[parts[0]] = parts[1]
    return out


def number(params, name, kind=float):
    raw = params.get(name, DEFAULTS.get(name))
    try:
        value = kind(float(raw)) if kind is int else kind(raw)
    except (TypeError, ValueError):
        raise BadParameter(f"parameter {name}={raw!r} is not a number")
    if kind is int and float(raw) != int(float(raw)):
        raise BadParameter(f"parameter {name}={raw} must be a whole number")
    if not math.isfinite(value):
        raise BadParameter(f"parameter {name}={raw} must be finite")
    return value


def contact_time(params):
    """Binary contact time of two flow particles (m_eff = m/2), SPEC.md 1."""
    d, rho = number(params, "diameter"), number(params, "density")
    kn, gn = number(params, "kn"), number(params, "gamman")
    meff = 0.5 * rho * math.pi / 6 * d ** 3
    w2 = kn / meff - 0.25 * gn ** 2
    if w2 <= 0:
        raise BadParameter(f"parameter gamman={gn} overdamps the contact "
                           f"(need gamman < 2 sqrt(kn/m_eff) = {2 * math.sqrt(kn / meff):.4g})")
    return math.pi / math.sqrt(w2)


def phase_locking(params):
    """dt, steps per phase bin and per period (SPEC.md 2, phase locking)."""
    f, nphase = number(params, "freq"), number(params, "nphase", int)
    period = 1.0 / f
    phase_steps = math.ceil(period / (nphase * number(params, "dt_max")) - 1e-9)
    return period / (nphase * phase_steps), phase_steps, nphase * phase_steps


def is_prime(n):
    if n < 2 or n % 2 == 0:
        return n == 2
    return all(n % k for k in range(3, math.isqrt(n) + 1, 2))


def validate(stage, params):
    """Refuse bad parameters with the parameter's name and its allowed range."""
    mode = params.get("mode", DEFAULTS["mode"])
    if mode not in MODES:
        raise BadParameter(f"parameter mode={mode!r} is not a vibration mode; allowed: "
                           + ", ".join(MODES))
    if stage == "base" and mode != "particles":
        raise BadParameter("mode mesh has no base stage (the bed stage makes the box)")
    if stage in ("base", "bed"):
        seed = number(params, "seed", int)
        if seed <= 10000 or not is_prime(seed) or seed in TEMPLATE_SEEDS:
            raise BadParameter(f"parameter seed={params.get('seed')} must be a prime > 10000 "
                               "(LIGGGHTS insert/pack) other than the particle-template seeds "
                               f"{', '.join(map(str, TEMPLATE_SEEDS))}; e.g. 15485863, 67867967, "
                               "104395301")
    for name in ("diameter", "density", "kn", "dt_max"):
        if number(params, name) <= 0:
            raise BadParameter(f"parameter {name}={params.get(name)} must be > 0")
    t_c = contact_time(params)
    dt_max = number(params, "dt_max")
    if dt_max > t_c / 20 and number(params, "dt_override", int) == 0:
        raise BadParameter(f"parameter dt_max={dt_max:g} is above t_c/20 = {t_c / 20:.4g} "
                           f"(contact time t_c = {t_c:.4g}); allowed 0 < dt_max <= t_c/20, "
                           "or set dt_override=1 on purpose")
    if stage in ("flow", "vibrate"):
        theta = number(params, "theta")
        if not 0 < theta < 90:
            raise BadParameter(f"parameter theta={theta:g} must lie in 0 < theta < 90 degrees")
    if stage == "vibrate":
        if number(params, "freq") <= 0:
            raise BadParameter(f"parameter freq={params.get('freq')} must be > 0 (1/t0)")
        if number(params, "Gamma") < 0:
            raise BadParameter(f"parameter Gamma={params.get('Gamma')} must be >= 0 (units of g)")
        for name in ("nphase", "cycles"):
            if number(params, name, int) < 1:
                raise BadParameter(f"parameter {name}={params.get(name)} must be a whole number >= 1")
        amplitude = number(params, "Gamma") / (2 * math.pi * number(params, "freq")) ** 2
        room = -number(params, "zlo") - 0.1
        if mode == "particles" and amplitude > room:
            raise BadParameter(f"amplitude A={amplitude:.4g} d (freq={params.get('freq')}, "
                               f"Gamma={params.get('Gamma')}) exceeds the room below the base "
                               f"({room:.3g} d); rebuild the base with zlo < {-(amplitude + 0.1):.3g}")


def as_number(text):
    """A VC-META value as a number where it is one."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return text
    return int(value) if value.is_integer() and "." not in str(text) and "e" not in str(text).lower() else value


def soften(params):
    """soften=s (>= 1) makes contacts s times softer at the same restitution and the
    same time step per contact time: kn -> kn/s, gamma_n, gamma_t -> gamma/sqrt(s),
    dt_max -> dt_max sqrt(s) (t_c grows as sqrt(s), so gamma t_c and e are unchanged;
    kt/kn is kept). The derived values are passed to the decks; meta.json records both."""
    s = number(params, "soften") if "soften" in params else 1.0
    if s < 1:
        raise BadParameter(f"parameter soften={params.get('soften')} must be >= 1")
    if s == 1:
        return
    root = math.sqrt(s)
    params["kn"] = repr(number(params, "kn") / s)
    params["gamman"] = repr(number(params, "gamman") / root)
    params["gammat"] = repr(float(params.get("gammat", 25.0)) / root)
    params["dt_max"] = repr(number(params, "dt_max") * root)


def resolve_params(scene, accuracy="reference", overrides=None):
    """The deck parameters of a stage: the scene's sizes, then the accuracy preset's
    contact and time-step knobs, then the overrides, with the softening rule applied."""
    params = read_vars(SCENES, "scene", scene)
    params.update(read_vars(PRESETS, "accuracy preset", accuracy))
    params.update({k: str(v) for k, v in (overrides or {}).items()})
    soften(params)
    return params


def overrides_of(items):
    """{NAME: VALUE} of --var NAME=VALUE items."""
    overrides = {}
    for item in items:
        if "=" not in item:
            raise BadParameter(f"--var {item!r}: expected NAME=VALUE")
        name, value = item.split("=", 1)
        overrides[name.strip()] = value.strip()
    return overrides


def stage_params(stage, scene, accuracy, var_items):
    """The parameters a stage runs with: scene, preset, --var overrides (and the vibrate
    stage's default cycles)."""
    params = resolve_params(scene, accuracy, overrides_of(var_items))
    if stage == "vibrate":
        params.setdefault("cycles", str(DEFAULTS["cycles"]))
    return params
