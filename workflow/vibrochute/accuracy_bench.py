"""The measurements behind workflow/bench_accuracy.py (make bench-accuracy): its cases
(one per setting of each knob), running their stages through stage.py, and what each
case yields (steady means with block SEs, profiles, cost, energy budget, a head-on
collision's restitution); from the reference run's dumps alone, the averaging length,
dump cadence and dump precision. The report is vibrochute.accuracy_report."""
import glob
import json
import math
import os
import subprocess
import sys
import time

from vibrochute import params
from vibrochute.accuracy_report import SCALARS, THETA
from vibrochute.energy import stage_dt, summarise, windows
from vibrochute.files import atomic_path
from vibrochute.layout import ROOT, SCENES
from vibrochute.profiles import bulk_series, profile_difference, read_csv
from vibrochute.stats import blocking


# ----------------------------------------------------------------------------- cases
def cases(scene, knobs):
    """(name, knob, label, vars, own_scene) for every run; vars go to flow and vibrate."""
    t_c = params.contact_time({})  # the study's contacts
    out = [("reference", "reference", "study: kn 2e5, dt 1e-4", {}, False)]
    if "soften" in knobs:
        for s in (3, 10, 30):
            out.append((f"soften{s}", "soften", f"kn/{s}, dt x {math.sqrt(s):.2f}", {"soften": s}, False))
    if "dt" in knobs:
        for n in (100, 20, 10, 6):
            v = {"dt_max": f"{t_c / n:.6g}"}
            if n <= 20:  # t_c/20 is the limit itself: rounding may put it a hair above
                v["dt_override"] = 1
            out.append((f"dt{n}", "dt", f"dt = t_c/{n}", v, False))
    if "domain" in knobs:
        base = params.read_vars(SCENES, "scene", scene)
        lx, ly, n = float(base["Lx"]), float(base["Ly"]), float(base["n_flow"])
        for big_lx, big_ly in ((12, 8), (20, 10)):
            if big_lx * big_ly <= lx * ly:
                continue
            nf = round(n * big_lx * big_ly / (lx * ly))
            out.append((f"domain{big_lx}x{big_ly}", "domain", f"{big_lx} x {big_ly} d base, {nf} particles, fast",
                        {"Lx": big_lx, "Ly": big_ly, "n_flow": nf, "accuracy": "fast"}, True))
    if "preset" in knobs or "domain" in knobs:
        for name in ("balanced", "fast"):
            out.append((f"preset-{name}", "preset", f"ACCURACY={name}", {"accuracy": name}, True))
    return out


# ------------------------------------------------------------------------- running
class Runner:
    def __init__(self, a):
        self.a, self.root = a, os.path.abspath(a.runs)

    def stage(self, name, d, upstream, extra):
        if os.path.exists(os.path.join(d, "done")):
            return
        extra = dict(extra)
        accuracy = extra.pop("accuracy", "reference")
        cmd = [sys.executable, os.path.join(ROOT, "workflow", "stage.py"), name, "--dir", d,
               "--scene", self.a.scene, "--accuracy", accuracy, "--mpirun", self.a.mpirun,
               "--stamp", os.path.join(d, "done")]
        if upstream:
            cmd += ["--upstream", upstream]
        for k, v in extra.items():
            cmd += ["--var", f"{k}={v}"]
        print(f"[bench-accuracy] {os.path.relpath(d, self.root)}", file=sys.stderr, flush=True)
        subprocess.run(cmd, check=True)

    def scene_state(self, name, scene_vars):
        """base and bed of a scene variant (own folder); returns the bed directory."""
        d = os.path.join(self.root, name)
        self.stage("base", os.path.join(d, "base"), None, scene_vars)
        self.stage("bed", os.path.join(d, "bed"), os.path.join(d, "base"), scene_vars)
        return os.path.join(d, "bed")

    def case(self, name, knob_vars, own_scene):
        a = self.a
        scene_vars = {k: v for k, v in knob_vars.items() if k in ("Lx", "Ly", "n_flow", "accuracy")}
        bed = self.scene_state(name if own_scene else "reference", scene_vars)
        dt = effective_dt(a.scene, knob_vars)
        flow_vars = dict(knob_vars, theta=THETA, flow_time=a.flow_time, nv_sample_time=a.sample_time,
                         nv_dump_every=max(1, round(a.dump_interval / dt)),
                         restart_every=max(1, round(50 / dt)), atom_format="text", atom_ext="txt")
        flow = os.path.join(self.root, name, "flow")
        self.stage("flow", flow, bed, flow_vars)
        vib_vars = dict(knob_vars, theta=THETA, freq=a.freq, Gamma=a.gamma, nphase=8, cycles=a.cycles,
                        restart_every=max(1, round(50 / dt)), atom_format="text", atom_ext="txt")
        vib = os.path.join(self.root, name, "vibrate")
        self.stage("vibrate", vib, flow, vib_vars)
        # the energy budget over a few more cycles from the steady vibrated state (its
        # every-step integrals slow LIGGGHTS down, so not during the timed stages)
        self.stage("vibrate", os.path.join(self.root, name, "energy"), vib,
                   dict(vib_vars, cycles=a.energy_cycles, energy_cycles=1, contact_dumps=0))
        return flow, vib


def knob_params(scene, knob_vars):
    """The parameters a case's stages run with (stage.py's own rules)."""
    overrides = {k: v for k, v in knob_vars.items() if k != "accuracy"}
    return params.resolve_params(scene, str(knob_vars.get("accuracy", "reference")), overrides)


def effective_dt(scene, knob_vars):
    """dt of the flow stage after the preset and softening rules of stage.py."""
    return params.number(knob_params(scene, knob_vars), "dt_max")


# ------------------------------------------------------------------------ analysis
def chutepost(a, *args):
    res = subprocess.run([a.chutepost, *args], capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"bench-accuracy: chutepost {' '.join(args)} failed:\n{res.stderr}")
    return res


def series_stats(a, run):
    """Mean and SE of each bulk series over its steady part (all of it if not steady)."""
    out = os.path.join(run, "steady.csv")
    if not os.path.exists(out):
        chutepost(a, "steady", "--run", run, "--no-contacts", "--frames-per-block",
                  str(a.frames_per_block), "-o", out)
    with open(out[:-4] + ".json") as fh:
        verdict = json.load(fh)
    rows = read_csv(out)
    start = verdict["from_index"] if verdict["steady"] else 0
    rows = rows[start:]
    stats = {k: (sum(r[k] for r in rows) / len(rows), blocking([r[k] for r in rows]).se) for k in SCALARS}
    stats["steady"] = verdict["steady"]
    stats["units"] = len(rows)
    stats["from_time"] = verdict.get("from_time")
    return stats


def profile(a, run, extra=(), name="profiles.csv"):
    out = os.path.join(run, name)
    if not os.path.exists(out):
        chutepost(a, "profiles", *extra, "--run", run, "--frames-per-block", str(a.frames_per_block), "-o", out)
    return read_csv(out)


def cost(run):
    with open(os.path.join(run, "meta.json")) as fh:
        meta = json.load(fh)
    tp = meta.get("throughput", {})
    loop, rate = tp.get("loop_time_s", float("nan")), tp.get("atom_steps_per_s", float("nan"))
    return loop, loop * rate, meta


def energy(run, from_time):
    """Energy budget of a stage over its steady part (None for runs made before the decks
    integrated it)."""
    if not os.path.exists(os.path.join(run, "energy.txt")):
        return None
    rows = windows(run, stage_dt(run))
    return summarise(rows, from_time)


def collision(scene, knob_vars):
    """Normal restitution of a head-on collision (decks/in.collision) with the contact
    parameters and time step a case runs with, and the continuous model's value: an
    error free of sampling noise."""
    deck = knob_params(scene, knob_vars)
    deck.pop("soften", None)  # already applied to kn, gamma and dt_max
    cmd = ["liggghts", "-in", os.path.join(ROOT, "decks", "in.collision"), "-log", "none", "-echo", "none",
           "-var", "deckdir", os.path.join(ROOT, "decks")]
    for k, v in deck.items():
        cmd += ["-var", k, str(v)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    got = {ln.split()[1]: float(ln.split()[2]) for ln in out.splitlines() if ln.startswith("VC-RESULT")}
    return got["restitution"], got["expected"]


def averaging_length(run, unit, first=8):
    """SE obtained against the sampled time: the steady series (units of `unit` t0: NV
    blocks, or cycles) cut to its first n units, n = first, 2 first, ..., all."""
    with open(os.path.join(run, "steady.json")) as fh:
        v = json.load(fh)
    rows = read_csv(os.path.join(run, "steady.csv"))[v["from_index"] if v["steady"] else 0:]
    full = sum(r["u_surface"] for r in rows) / len(rows)
    out, n = [], first
    while n <= len(rows):
        xs = [r["u_surface"] for r in rows[:n]]
        mean = sum(xs) / n
        out.append((n * unit, blocking(xs).se / full, (mean - full) / full))
        n *= 2
    if out and out[-1][0] != len(rows) * unit:
        xs = [r["u_surface"] for r in rows]
        out.append((len(rows) * unit, blocking(xs).se / full, 0.0))
    return out


def ref_frames(run, kind):
    names = glob.glob(os.path.join(run, "dumps", f"{kind}.*.txt"))
    return sorted(names, key=lambda p: int(os.path.basename(p).split(".")[1]))


def cadence(a, ref_flow, ref_prof):
    """Profiles from every k-th NV frame against those from every frame."""
    atoms, contacts = ref_frames(ref_flow, "atoms"), ref_frames(ref_flow, "contacts")
    out = []
    us_ref = bulk_series(a.chutepost, os.path.join(ref_flow, "profiles.csv"), THETA)["u_surface"]
    for k in (1, 2, 4, 8, 16):
        if len(atoms) // k < 8:
            break
        name = f"profiles_every{k}.csv"
        extra = [*atoms[::k], "--contacts", ",".join(contacts[::k])] if k > 1 else []
        rows = ref_prof if k == 1 else profile(a, ref_flow, extra, name)
        rel = profile_difference(rows, ref_prof, "s_zz")["rms_rel"]
        us = bulk_series(a.chutepost, os.path.join(ref_flow, name if k > 1 else "profiles.csv"), THETA)["u_surface"]
        out.append((k * a.dump_interval, len(atoms[::k]), (us[0] - us_ref[0]) / us_ref[0], us[1] / us_ref[0], rel))
    return out


def rewrite_g6(src, dst):
    """A text dump as LIGGGHTS writes it without dump_modify format: numbers at %g."""
    with atomic_path(dst) as tmp, open(src) as fh, open(tmp, "w") as out:
        in_items = False
        for line in fh:
            if line.startswith("ITEM:"):
                in_items = line.startswith("ITEM: ATOMS") or line.startswith("ITEM: ENTRIES")
                out.write(line)
            elif in_items:
                out.write(" ".join(v if v.lstrip("-").isdigit() else "%g" % float(v) for v in line.split()) + "\n")
            else:
                out.write(line)


def precision(a, ref_flow, ref_prof):
    d = os.path.join(ref_flow, "g6")
    os.makedirs(d, exist_ok=True)
    names = {}
    for kind in ("atoms", "contacts"):
        names[kind] = []
        for src in ref_frames(ref_flow, kind):
            dst = os.path.join(d, os.path.basename(src))
            if not os.path.exists(dst):
                rewrite_g6(src, dst)
            names[kind].append(dst)
    rows = profile(a, ref_flow, [*names["atoms"], "--contacts", ",".join(names["contacts"])], "profiles_g6.csv")
    worst = {}
    for field in ("phi", "ux", "s_zz", "s_zx", "mu_zz"):
        z = [abs(r[field] - q[field]) / q[field + "_se"] for r, q in zip(rows, ref_prof)
             if q["phi"] > 0.3 and q[field + "_se"] > 0]
        rel = [abs(r[field] - q[field]) / abs(q[field]) for r, q in zip(rows, ref_prof)
               if q["phi"] > 0.3 and q[field] != 0]
        worst[field] = (max(rel), max(z))
    return worst


# ---------------------------------------------------------------------- measuring
def measure(a):
    """Every case's results (the reference first) and the reference-only measurements;
    a failed stage is a row saying so, a failed reference ends the benchmark."""
    knobs = set(a.knobs.split(","))
    run = Runner(a)
    started = time.time()
    results = []
    todo = cases(a.scene, knobs)
    for k, (name, knob, label, kv, own) in enumerate(todo, 1):
        print(f"[bench-accuracy] case {k}/{len(todo)}: {name} ({label}); "
              f"{time.time() - started:.0f} s so far", file=sys.stderr, flush=True)
        try:
            flow, vib = run.case(name, kv, own)
        except subprocess.CalledProcessError as exc:
            results.append(dict(name=name, knob=knob, label=label, failed=f"stage failed (exit {exc.returncode})"))
            continue
        nv, vb = series_stats(a, flow), series_stats(a, vib)
        loop_f, as_f, meta_f = cost(flow)
        loop_v, as_v, _ = cost(vib)
        vib_energy = energy(os.path.join(os.path.dirname(vib), "energy"), None)
        e_n = collision(a.scene, kv)
        results.append(dict(name=name, knob=knob, label=label, nv=nv, vib=vb, flow=flow, vibdir=vib, energy=vib_energy,
                            restitution=e_n,
                            prof=profile(a, flow), loop=loop_f + loop_v, atom_steps=as_f + as_v,
                            dt=meta_f.get("dt"), kn=meta_f["params"].get("kn", "2e5")))
    ref = results[0]
    if "failed" in ref:
        sys.exit("bench-accuracy: the reference case failed; nothing to compare with")
    extra = {"averaging": averaging_length(ref["flow"], a.frames_per_block * a.dump_interval),
             "averaging_vibrated": averaging_length(ref["vibdir"], 1.0, first=4),
             "cadence": cadence(a, ref["flow"], ref["prof"]),
             "precision": precision(a, ref["flow"], ref["prof"])}
    return results, ref, extra

