#!/usr/bin/env python3
"""Run one LIGGGHTS stage of a vibrochute case: validate, (re)start, monitor, record.

    stage.py STAGE --dir DIR [--upstream DIR] [--scene NAME] [--accuracy NAME] [--var NAME=VALUE ...]

STAGE is base, bed, flow or vibrate (decks/in.STAGE). The stage runs in DIR: restarts
in DIR/restart, dumps in DIR/dumps, the LIGGGHTS log in DIR/log.lammps, the metadata
of the parameters actually used in DIR/meta.json, and a stamp file (--stamp) once it
has finished. Re-running the same command after an interruption continues from the
newest restart in DIR; a finished stage is not run again (a vibrate stage asked for
more cycles continues from where it ended). Parameters are checked before any step
runs. Exit status: 0 done, 2 bad parameters, 3 LIGGGHTS failed, 130 interrupted.
"""

import argparse
import glob
import json
import math
import os
import re
import shlex
import signal
import subprocess
import sys
import time

from warm_start import WarmStartError, warm_start

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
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


def as_number(text):
    """A VC-META value as a number where it is one."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return text
    return int(value) if value.is_integer() and "." not in str(text) and "e" not in str(text).lower() else value


def write_atomic(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def write_plane_stl(path, lx, ly, z):
    """A flat plane covering the periodic box at height z (two facets, normal +z)."""
    corners = [(0, 0), (lx, 0), (lx, ly), (0, ly)]
    text = "solid base_plane\n"
    for tri in ((0, 1, 2), (0, 2, 3)):
        text += " facet normal 0 0 1\n  outer loop\n"
        for k in tri:
            text += f"   vertex {corners[k][0]:.17g} {corners[k][1]:.17g} {z:.17g}\n"
        text += "  endloop\n endfacet\n"
    write_atomic(path, text + "endsolid base_plane\n")


def own_restarts(stage_dir):
    """(step, path) of this stage's restarts, newest last."""
    found = []
    rdir = os.path.join(stage_dir, "restart")
    if os.path.isdir(rdir):
        for name in os.listdir(rdir):
            m = re.fullmatch(r"state\.(\d+)\.restart", name)
            if m and os.path.getsize(os.path.join(rdir, name)) > 0:
                found.append((int(m.group(1)), os.path.join(rdir, name)))
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    final = os.path.join(stage_dir, "final.restart")
    if meta and "final_step" in meta and os.path.exists(final):
        found.append((int(meta["final_step"]), final))
    return sorted(found)


def load_json(path):
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None


def fmt_duration(seconds):
    seconds = int(max(seconds, 0))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else f"{m}m{s:02d}s"


class Progress:
    """Progress of a LIGGGHTS run from its thermo lines: one updating line on a
    terminal, a line every 10 % (or minute) otherwise. The rate (and so the time left)
    is that of the last RATE_WINDOW seconds: on a shared machine the rate since the
    start says little about the next hour."""

    RATE_WINDOW = 300.0

    def __init__(self, label, clock=time.time, out=sys.stderr):
        self.label = label
        self.total = None
        self.clock = clock
        self.out = out
        self.tty = out.isatty()
        self.samples = []  # (time, step) of the last RATE_WINDOW seconds
        self.last_print = 0.0
        self.last_fraction = -1.0

    def rate(self, now, step):
        """Steps per second over the kept samples (None before the second sample)."""
        if step < self.samples[-1][1]:  # a new count (reset_timestep)
            self.samples = []
        self.samples.append((now, step))
        while len(self.samples) > 2 and now - self.samples[1][0] >= self.RATE_WINDOW:
            self.samples.pop(0)
        t_first, s_first = self.samples[0]
        return (step - s_first) / (now - t_first) if now - t_first > 1e-3 else None

    def update(self, step, sim_time, extra):
        now = self.clock()
        if not self.samples:
            self.samples.append((now, step))
            return
        rate = self.rate(now, step)
        if rate is None:
            return
        text = f"[{self.label}] step {step}"
        fraction = None
        if self.total:
            fraction = min(step / self.total, 1.0)
            text += f"/{self.total} ({100 * fraction:.1f}%)"
        text += f"  t={sim_time:.4g} t0  {rate:.0f} steps/s"
        if fraction is not None and rate > 0:
            text += f"  left {fmt_duration((self.total - step) / rate)}"
        text += f"  {extra}"
        if self.tty:
            if now - self.last_print > 0.5:
                self.out.write("\r\033[K" + text)
                self.out.flush()
                self.last_print = now
        elif (fraction is not None and fraction - self.last_fraction >= 0.1) or now - self.last_print > 60:
            self.out.write(text + "\n")
            self.last_print, self.last_fraction = now, fraction if fraction is not None else -1

    def done(self):
        if self.tty and self.last_print:
            self.out.write("\n")


THERMO_HEAD = re.compile(r"^\s*Step\s+time\s+ke_pp")
LOOP_LINE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def run_liggghts(cmd, log_path, label, meta_out, total_key, stage_dir=None):
    """Run LIGGGHTS, follow its output; return (exit code, first VC-ERROR text, saw_thermo).
    With stage_dir, its intermediate restarts are pruned to the RUNNING_RESTARTS newest
    as the run goes (a 2000 t0 flow writes 200 of them); the newest may be half written
    when a machine goes away, the two before it are whole."""
    progress = Progress(label)
    interrupted = []
    error_text, saw_thermo, in_thermo = None, False, False
    loop_time = atom_steps = 0.0
    env = dict(os.environ)
    if os.geteuid() == 0:  # OpenMPI refuses root unless told
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            env=env, text=True, errors="replace", start_new_session=True)

    def forward(signum, _frame):
        interrupted.append(signum)
        try:
            os.killpg(proc.pid, signum)
        except ProcessLookupError:
            pass
    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    tail = []
    try:
        for line in proc.stdout:
            tail = (tail + [line])[-40:]
            if line.startswith("VC-ERROR:"):
                error_text = error_text or line.strip()
            elif line.startswith("VC-META "):
                parts = line.split()
                if len(parts) >= 3:
                    meta_out[parts[1]] = parts[2]
                    if parts[1] == total_key:
                        progress.total = int(float(parts[2]))
            elif THERMO_HEAD.match(line):
                in_thermo = True
            elif in_thermo:
                fields = line.split()
                try:
                    step, sim_time, ke = int(fields[0]), float(fields[1]), float(fields[2])
                    saw_thermo = True
                    progress.update(step, sim_time, f"KE/N={ke:.3g}")
                    if stage_dir:
                        prune_restarts(stage_dir, keep=RUNNING_RESTARTS, running=True)
                except (ValueError, IndexError):
                    in_thermo = False
            m = LOOP_LINE.match(line)
            if m:
                loop_time += float(m.group(1))
                atom_steps += float(m.group(3)) * float(m.group(4))
        proc.wait()
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        progress.done()
    if loop_time > 0:
        meta_out["loop_time_s"] = loop_time
        meta_out["atom_steps_per_s"] = atom_steps / loop_time
    if interrupted:
        return -interrupted[0], None, saw_thermo
    if proc.returncode != 0 and error_text is None:
        errors = [l.strip() for l in tail if "ERROR" in l]
        error_text = errors[0] if errors else "".join(tail[-10:]).strip()
    return proc.returncode, error_text, saw_thermo


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", choices=STAGES)
    p.add_argument("--dir", required=True, help="stage directory")
    p.add_argument("--upstream", help="directory of the previous stage (its final.restart)")
    p.add_argument("--scene", default="paper", help="scene preset (workflow/scenes/NAME.vars)")
    p.add_argument("--accuracy", default="reference",
                   help="accuracy preset (workflow/presets/NAME.vars; docs/measured/accuracy.md)")
    p.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                   help="deck parameter (repeatable); overrides the scene")
    p.add_argument("--mpirun", default=os.environ.get("MPIRUN", "mpirun -np 2"),
                   help="launcher prefix (default: $MPIRUN or 'mpirun -np 2'; '' = serial)")
    p.add_argument("--liggghts", default=os.environ.get("LIGGGHTS", "liggghts"))
    p.add_argument("--stamp", help="file to create when the stage has finished")
    p.add_argument("--extend", action="store_true",
                   help="flow: continue a finished stage to a longer flow_time")
    return p.parse_args(argv)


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


def collect_params(args):
    overrides = {}
    for item in args.var:
        if "=" not in item:
            raise BadParameter(f"--var {item!r}: expected NAME=VALUE")
        name, value = item.split("=", 1)
        overrides[name.strip()] = value.strip()
    params = resolve_params(args.scene, args.accuracy, overrides)
    if args.stage == "vibrate":
        params.setdefault("cycles", str(DEFAULTS["cycles"]))
    return params


def check_identity(stage, stage_dir, params, extend=False):
    meta = load_json(os.path.join(stage_dir, "meta.json"))
    if not meta:
        return
    old = meta.get("params", {})
    for name in IDENTITY[stage]:
        a, b = old.get(name), params.get(name)
        if a is not None and b is not None and a != b:
            raise BadParameter(f"{stage_dir} was run with {name}={a}, now asked for {name}={b}; "
                               "use another RUNS directory or remove that one")
    if (stage == "flow" and old.get("flow_time") is not None and "flow_time" in params
            and number(old, "flow_time") != number(params, "flow_time")):
        return check_flow_extension(stage_dir, meta, params, extend)
    if stage == "vibrate" and meta.get("final_step") is not None:
        _, _, period_steps = phase_locking(params)
        wanted = number(params, "cycles", int) * period_steps
        if wanted < int(meta["final_step"]):
            done = int(meta["final_step"]) // period_steps
            raise BadParameter(f"{stage_dir} already holds {done} cycles; asked for cycles="
                               f"{params.get('cycles')}: ask for at least {done} (more continue it)")
    return False


def flow_steps(params):
    """(sample_from, flow_steps) as decks/in.flow computes them: whole dump intervals."""
    dt, every = number(params, "dt_max"), number(params, "nv_dump_every", int)
    sample = math.ceil(number(params, "nv_sample_time") / dt / every) * every
    total = math.ceil(number(params, "flow_time") / dt / every) * every
    return total - sample, total


def check_flow_extension(stage_dir, meta, params, extend):
    """A finished flow stage asked for a longer flow_time continues (with --extend) from
    its final state; True when it will. Refused: an unfinished stage, a shorter time,
    no --extend, or vibrated cases that started from the present final state."""
    old_time = meta["params"]["flow_time"]
    asked = params.get("flow_time")
    final = meta.get("final_step")
    if meta.get("status") != "done" or final is None:
        raise BadParameter(f"{stage_dir} was run with flow_time={old_time} and did not finish; "
                           f"finish it with flow_time={old_time} first (now asked for {asked})")
    if flow_steps(params)[1] < int(final):
        raise BadParameter(f"{stage_dir} already holds flow_time={old_time} (step {final}); asked "
                           f"for flow_time={asked}: ask for at least {old_time} (more continue it)")
    if not extend:
        raise BadParameter(f"{stage_dir} was run with flow_time={old_time}, now asked for "
                           f"flow_time={asked}; to continue it to {asked}, pass --extend "
                           f"(make extend-flow FLOW_TIME={asked}), or use another RUNS directory")
    cases = sorted(os.path.dirname(os.path.dirname(m)) for m in
                   glob.glob(os.path.join(os.path.dirname(stage_dir), "*", "vibrate", "meta.json")))
    if cases:
        raise BadParameter(f"extending {stage_dir} would change the starting state of the vibrated "
                           f"cases {', '.join(cases)}; remove them first or use another RUNS directory")
    return True


def prepare_flow_extension(stage_dir, params, stamp):
    """Before a flow stage continues: its stamp goes (make must not see a finished stage
    while it runs), and the NV dumps before the new sample window move to
    dumps.before<step>/ (kept: nothing a user ran is lost)."""
    if stamp and os.path.exists(stamp):
        os.remove(stamp)
    sample_from, _ = flow_steps(params)
    dumps = os.path.join(stage_dir, "dumps")
    aside = os.path.join(stage_dir, f"dumps.before{sample_from}")
    for name in sorted(os.listdir(dumps)) if os.path.isdir(dumps) else []:
        m = re.match(r"[a-z]+\.(\d+)\.", name)
        if m and int(m.group(1)) < sample_from:
            os.makedirs(aside, exist_ok=True)
            os.replace(os.path.join(dumps, name), os.path.join(aside, name))


def main(argv=None):
    args = parse_args(argv if argv is not None else sys.argv[1:])
    stage_dir = os.path.abspath(args.dir)
    label = f"{args.stage} {os.path.relpath(stage_dir)}"
    try:
        params = collect_params(args)
        validate(args.stage, params)
        extending = check_identity(args.stage, stage_dir, params, args.extend)
        mode = params.get("mode", DEFAULTS["mode"])
        upstream_restart = None
        new_box = args.stage == "bed" and mode == "mesh"
        if args.stage != "base" and not new_box:
            if not args.upstream:
                raise BadParameter(f"stage {args.stage} needs --upstream (the previous stage)")
            upstream_restart = os.path.join(os.path.abspath(args.upstream), "final.restart")
            if not os.path.exists(upstream_restart):
                raise BadParameter(f"parameter restart_in={upstream_restart}: input restart not "
                                   f"found (run the previous stage first)")
    except BadParameter as exc:
        print(f"stage.py {args.stage}: error: {exc}", file=sys.stderr)
        return 2

    for sub in ("restart", "dumps"):
        os.makedirs(os.path.join(stage_dir, sub), exist_ok=True)
    if mode == "mesh" and "mesh_file" not in params:
        stl = os.path.join(stage_dir, "base_plane.stl")
        write_plane_stl(stl, number(params, "Lx"), number(params, "Ly"), number(params, "base_top"))
        params["mesh_file"] = stl
    if new_box:
        params["new_box"] = "1"
    warm_record = None
    if args.stage == "flow":
        bed_meta = load_json(os.path.join(os.path.abspath(args.upstream), "meta.json")) or {}
        try:
            formula, warm_record = warm_start(params, bed_meta.get("scene_info", {}))
        except WarmStartError as exc:
            print(f"stage.py flow: error: {exc}", file=sys.stderr)
            return 2
        if formula:
            params["warm_start"], params["warm_ux"] = "1", formula

    # Written first so that an interrupted stage still knows what it was running.
    old_meta = load_json(os.path.join(stage_dir, "meta.json")) or {}
    if extending:
        prepare_flow_extension(stage_dir, params, args.stamp)
        print(f"[{label}] continuing from flow_time={old_meta['params']['flow_time']} to "
              f"{params['flow_time']} t0", file=sys.stderr)
    # flow times a continued flow stage ran to before (the NV dumps of each are set aside)
    extended_from = list(old_meta.get("extended_from") or [])
    if extending:
        extended_from.append(old_meta["params"]["flow_time"])
    if old_meta.get("status") != "done" or extending:
        running = {"stage": args.stage, "status": "running", "params": params}
        if extended_from:
            running["extended_from"] = extended_from
        if extending:  # final.restart stays the state to continue from (own_restarts)
            running["final_step"] = old_meta["final_step"]
        write_atomic(os.path.join(stage_dir, "meta.json"),
                     json.dumps(running, indent=2, sort_keys=True) + "\n")
    total_key = {"flow": "flow_steps", "vibrate": "vib_steps"}.get(args.stage)
    attempts = 0
    while True:
        restarts = own_restarts(stage_dir) if args.stage != "base" else []
        resume = bool(restarts)
        run_vars = dict(params)
        run_vars["restart_in"] = restarts[-1][1] if resume else (upstream_restart or "none")
        run_vars["resume"] = "1" if resume else "0"
        run_vars["outdir"] = stage_dir
        run_vars["deckdir"] = DECKS
        log_path = os.path.join(stage_dir, "log.lammps")
        # keep every attempt's log and energy budget (LIGGGHTS would overwrite them)
        for kept in (log_path, os.path.join(stage_dir, "energy.txt")):
            keep_attempt(kept)
        cmd = shlex.split(args.mpirun) + ["stdbuf", "-o0", "-e0", args.liggghts,
                                          "-in", os.path.join(DECKS, f"in.{args.stage}"),
                                          "-log", log_path, "-echo", "none"]
        for name, value in sorted(run_vars.items()):
            cmd += ["-var", name, str(value)]
        if resume:
            print(f"[{label}] resuming from {os.path.relpath(restarts[-1][1])} (step {restarts[-1][0]})",
                  file=sys.stderr)
        meta_run = {}
        rc, error_text, saw_thermo = run_liggghts(cmd, log_path, label, meta_run, total_key, stage_dir)
        if rc == 0:
            break
        if rc in (-signal.SIGINT, 130, -signal.SIGTERM) or (error_text is None and rc < 0):
            print(f"[{label}] interrupted; run the same command again to resume from the "
                  "newest restart", file=sys.stderr)
            return 130
        if resume and not saw_thermo and attempts == 0 and "restart" in (error_text or "").lower():
            bad = restarts[-1][1]
            print(f"[{label}] restart {bad} is unreadable ({error_text}); setting it aside "
                  "and trying the previous one", file=sys.stderr)
            os.replace(bad, bad + ".bad")
            attempts += 1
            continue
        hint = ""
        if "Lost atoms" in (error_text or ""):
            hint = ("\n  lost atoms mean the run blew up: time step too large for the contact "
                    "stiffness, or contacts too soft")
        print(f"stage.py {args.stage}: LIGGGHTS failed (exit {rc}) in {stage_dir}: {error_text}{hint}\n"
              f"  full log: {log_path}", file=sys.stderr)
        return 3

    meta = {
        "stage": args.stage,
        "status": "done",
        "scene": args.scene,
        "accuracy": args.accuracy,
        "mode": mode,
        "params": params,
        "upstream": os.path.abspath(args.upstream) if args.upstream else None,
        "launcher": args.mpirun,
        "derived": {k: as_number(v) for k, v in meta_run.items()
                    if k not in ("loop_time_s", "atom_steps_per_s")},
        "throughput": {k: meta_run[k] for k in ("loop_time_s", "atom_steps_per_s") if k in meta_run},
        "contact_time": contact_time(params),
        "particle_mass": number(params, "density") * math.pi / 6 * number(params, "diameter") ** 3,
        "mass_convention": "m = rho_p pi d^3 / 6; default rho_p = 6/pi gives m = 1 (SPEC.md 1)",
        "base_top": number(params, "base_top"),
        "flow_type": 1 if mode == "mesh" else 2,
        "base_type": 2 if mode == "mesh" else 1,
        "atom_columns": ATOM_COLUMNS,
        "contact_keywords": CONTACT_KEYWORDS,
        "wall_contact_keywords": WALL_CONTACT_KEYWORDS if mode == "mesh" else None,
    }
    if args.stage == "vibrate":
        try:
            meta["vibration"] = vibration_record(params, meta_run)
        except BadParameter as exc:
            print(f"stage.py vibrate: error in {stage_dir}: {exc}\n  full log: {log_path}",
                  file=sys.stderr)
            return 3
    upstream_meta = load_json(os.path.join(args.upstream, "meta.json")) if args.upstream else None
    # Facts about the scene found by earlier stages (base and bed particle counts, base
    # heights) travel down the chain so that every stage's meta.json is complete.
    scene_info = dict(upstream_meta.get("scene_info", {})) if upstream_meta else {}
    for key in ("n_base", "base_zmax", "base_zmean", "n_flow", "bed_top"):
        if key in meta_run:
            scene_info[key] = float(meta_run[key])
    meta["scene_info"] = scene_info
    if extended_from:
        meta["extended_from"] = extended_from
    if warm_record:
        meta["warm_start"] = warm_record
    meta["box"] = {"Lx": number(params, "Lx"), "Ly": number(params, "Ly"),
                   "zlo": number(params, "zlo")}
    meta["density"] = number(params, "density")
    if "dt" in meta_run:
        meta["dt"] = float(meta_run["dt"])
    if args.stage in ("flow", "vibrate"):
        theta = number(params, "theta")
        meta["theta"] = theta
        meta["gravity"] = [math.sin(math.radians(theta)), 0.0, -math.cos(math.radians(theta))]
    # the step of final.restart, as the deck printed it (a stage asked for fewer steps
    # than it already ran ends where it was)
    if args.stage in ("flow", "vibrate") and "final_step" in meta_run:
        meta["final_step"] = int(float(meta_run["final_step"]))
    else:
        meta["final_step"] = None
    write_atomic(os.path.join(stage_dir, "meta.json"), json.dumps(meta, indent=2, sort_keys=True) + "\n")
    prune_restarts(stage_dir)
    if args.stamp:
        write_atomic(args.stamp, time.strftime("%Y-%m-%dT%H:%M:%S\n"))
    print(f"[{label}] done", file=sys.stderr)
    return 0


def keep_attempt(path):
    """Move path aside as path.1, path.2, ... (the first free number)."""
    if not os.path.exists(path):
        return
    k = 1
    while os.path.exists(f"{path}.{k}"):
        k += 1
    os.replace(path, f"{path}.{k}")


RUNNING_RESTARTS = 3


def dump_frames(stage_dir):
    """{step: [paths]} of the frames in the stage's dumps/ (atoms.<step>.<ext>,
    contacts.<step>.txt, ...)."""
    frames = {}
    ddir = os.path.join(stage_dir, "dumps")
    for name in sorted(os.listdir(ddir)) if os.path.isdir(ddir) else []:
        m = re.fullmatch(r"[A-Za-z_]+\.(\d+)\..+", name)
        if m:
            frames.setdefault(int(m.group(1)), []).append(os.path.join(ddir, name))
    return frames


def window_start(steps, first_frame):
    """The newest of the restart steps from which a resume rewrites every frame (a
    resumed run rewrites the frames from its restart on, and only those): the newest
    at or before the first frame, None if there is none."""
    return max((s for s in steps if s <= first_frame), default=None)


def prune_restarts(stage_dir, keep=2, running=False):
    """Keep the newest intermediate restarts (final.restart stays). While running, keep
    also the one a resume must start from if the frames dumped so far are lost with the
    machine (the start of the NV sample window of a flow; workflow/pack_state.py packs
    it)."""
    rdir = os.path.join(stage_dir, "restart")
    if not os.path.isdir(rdir):
        return
    found = sorted((int(m.group(1)), n) for n in os.listdir(rdir)
                   if (m := re.fullmatch(r"state\.(\d+)\.restart", n)))
    protect = None
    if running and found[:-keep]:  # list the dumps only when something is to be pruned
        frames = dump_frames(stage_dir)
        protect = window_start([s for s, _ in found], min(frames)) if frames else None
    for step, name in found[:-keep]:
        if step != protect:
            os.remove(os.path.join(rdir, name))


if __name__ == "__main__":
    sys.exit(main())
