"""Parameters of a stage: the scene and accuracy-preset files, the defaults and checks
of the decks (vibrochute.decks), the few checks only the workflow can make, and what is
derived from the parameters (contact time, phase locking, softening)."""
import math
import re
import os

from . import decks
from .layout import MODES, PRESETS, SCENES, BadParameter

# The decks' defaults (the study's values): the decks are the one place they are set.
DEFAULTS = decks.all_defaults()

# Settings of the workflow's own steps, not deck variables (warm starts, softening,
# CYCLES=auto durations): --var accepts them too.
WORKFLOW_KNOBS = ("soften", "flow_init", "flow_init_us", "flow_init_I", "flow_init_phi",
                  "vib_chunk_time", "vib_max_time", "steady_block_time", "steady_min_time",
                  "steady_rel_tol", "vib_from")

# Parameters that define what a stage directory holds: a second run of the same
# directory with other values would mix two cases, so it is refused.
IDENTITY = {
    "base": ["Lx", "Ly", "zlo", "seed", "density", "kn", "gamman", "mu", "soften"],
    "bed": ["n_flow", "mode", "seed"],
    # flow_time is checked apart: a longer one continues a finished stage (--extend)
    "flow": ["theta", "nv_sample_time", "nv_dump_every", "atom_format",
             "contact_dumps", "kn", "dt_max", "flow_init", "flow_init_us"],
    "vibrate": ["theta", "freq", "Gamma", "nphase", "mode", "atom_format",
                "contact_dumps", "kn", "dt_max", "vib_sample_time", "frame_budget", "vib_from"],
}

# What an identity parameter recorded before it existed stands for: a stage without it
# was run the one way there was then.
IDENTITY_UNSET = {"vib_from": "nv"}

# Seeds of the particle templates and distributions in decks/in.base and in.bed: LIGGGHTS
# refuses an insertion seed equal to one of them.
TEMPLATE_SEEDS = (15485867, 32452843, 49979687, 86028121)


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


def validate(stage, params, liggghts=None):
    """Refuse bad parameters with the parameter's name and its allowed range: the checks
    only the workflow makes here, then the deck's own (decks.check)."""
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
    if stage == "vibrate":
        neighbour_of(params.get("vib_from"))
    for name, value in params.items():
        if is_number(DEFAULTS.get(name)) and not is_number(value):
            raise BadParameter(f"parameter {name}={value!r} is not a number")
    decks.check(stage, deck_vars(params), liggghts or os.environ.get("LIGGGHTS", "liggghts"))


VIB_FROM_FORMAT = re.compile(r"(?P<freq>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?:-n(?P<nphase>[1-9]\d*))?")


def neighbour_of(vib_from):
    """Where a vibrated case starts (vib_from, make's VIB_FROM): None from the NV flow
    (nv, or unset), else (F, N): the case at frequency F binned in N phases, N None for the
    case's own phase bins. BadParameter for anything else, saying what was expected."""
    if vib_from in (None, "", "nv"):
        return None
    m = VIB_FROM_FORMAT.fullmatch(str(vib_from))
    if not m:
        raise BadParameter(f"vib_from (VIB_FROM) {vib_from!r}: expected nv, a frequency F, or F-nN "
                           "(F binned in N phases), e.g. 0.2 or 0.1-n8")
    return m.group("freq"), m.group("nphase")


def start_identity(vib_from, nphase):
    """vib_from as a case's identity compares it: nv for the NV flow, F for the case at F
    with the same phase bins however written (F, or F-nN with N the case's nphase), else
    F-nN."""
    neighbour = neighbour_of(vib_from)
    if neighbour is None:
        return "nv"
    freq, other_n = neighbour
    return freq if other_n in (None, str(nphase)) else f"{freq}-n{other_n}"


def is_number(text):
    try:
        return text is not None and math.isfinite(float(text))
    except (TypeError, ValueError):
        return False


def deck_vars(params):
    """The parameters the decks take (the workflow's own knobs left out)."""
    return {k: v for k, v in params.items() if k not in WORKFLOW_KNOBS}


# What sets the derived values a user most often tries to set.
DERIVED_FROM = {
    "dt": "dt_max (the flow stages run at dt_max; the vibrate stage at the largest step "
          "<= dt_max that locks nphase dumps per period)",
    "amplitude": "Gamma and freq (A = Gamma g / (2 pi f)^2)",
    "t_c": "kn, gamman and density (the contact time)",
    "pmass": "density and diameter (m = rho_p pi d^3 / 6)",
    "kt": "kt_ratio (kt = kt_ratio kn)",
}


def check_names(overrides):
    """Refuse a --var name that no deck takes: a derived one says what sets it."""
    for name in overrides:
        if name in DEFAULTS or name in WORKFLOW_KNOBS:
            continue
        derived = decks.derived_names()
        if name in derived:
            source = DERIVED_FROM.get(name, "what it is computed from")
            raise BadParameter(f"parameter {name} is computed by the decks ({derived[name]}), not "
                               f"set: set {source}")
        raise BadParameter(f"unknown parameter {name}: no deck takes it (the decks' parameters "
                           f"are their `variable NAME index` lines; docs/pipeline.md)")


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
    per_angle(params, (overrides or {}).get("theta", params.get("theta")))
    params.update({k: str(v) for k, v in (overrides or {}).items()})
    soften(params)
    return params


def per_angle(params, theta):
    """Apply a scene's per-angle defaults, NAME@THETA VALUE lines (the paper scene's warm
    start at 24 degrees), for this theta; drop the others. Overrides still win."""
    for key in [k for k in params if "@" in k]:
        name, at = key.split("@", 1)
        value = params.pop(key)
        try:
            matches = theta is not None and float(at) == float(theta)
        except ValueError:
            raise BadParameter(f"scene key {key}: expected NAME@THETA with THETA an angle in degrees")
        if matches:
            params[name] = value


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
    overrides = overrides_of(var_items)
    check_names(overrides)
    params = resolve_params(scene, accuracy, overrides)
    if stage == "vibrate":
        params.setdefault("cycles", str(DEFAULTS["cycles"]))
    return params
