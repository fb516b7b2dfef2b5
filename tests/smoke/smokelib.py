"""Helpers of the LIGGGHTS smoke tests: run the pipeline on the smoke scene and read
what it wrote (text and binary atom dumps, local dumps, STL dumps, logs, metadata)."""

import glob
import json
import math
import os
import re
import struct
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STAGE = [sys.executable, os.path.join(REPO, "workflow", "stage.py")]
# Smoke states shared by the tests (built by make_states.py, the CTest fixture).
RUNS = os.environ.get("VC_SMOKE_RUNS", os.path.join(REPO, "build", "smoke-runs"))
TEXT_DUMPS = ["--var", "atom_format=text", "--var", "atom_ext=txt"]
# One rank, not bound to a core: OpenMPI binds a 1-rank job to core 0 by default, so two
# such runs side by side (ctest -j 2) would share one core.
SERIAL = "mpirun -np 1 --bind-to none"
from vibrochute.thermo import thermo_rows  # noqa: F401  (the tests read logs through smokelib)


def make(*targets, runs=RUNS, mode="particles", extra=()):
    """Run make targets of the pipeline on the smoke scene, one rank."""
    cmd = ["make", "-C", REPO, "--no-print-directory", f"RUNS={runs}", "SCENE=smoke",
           f"MODE={mode}", "NP=1", "VARS=atom_format=text atom_ext=txt", *extra, *targets]
    subprocess.run(cmd, check=True)


def kill_when(cmd, path, timeout=120):
    """Start cmd in its own process group and SIGKILL the group (a machine going away:
    no clean-up at all) once path exists; False if it ended or timed out before."""
    import signal
    import time
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + timeout
    while not os.path.exists(path) and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    if proc.poll() is not None or not os.path.exists(path):
        proc.kill()
        proc.wait()
        return False
    time.sleep(0.3)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return True


def scene_dir(mode="particles", runs=RUNS):
    return os.path.join(runs, f"smoke-{mode}")


def stage(*args, check=False):
    """Run workflow/stage.py serially; returns the CompletedProcess (text output)."""
    env = dict(os.environ, MPIRUN=SERIAL)
    return subprocess.run(STAGE + list(args) + ["--scene", "smoke"], env=env, text=True,
                          capture_output=True, check=check)


def load_meta(stage_dir):
    with open(os.path.join(stage_dir, "meta.json")) as fh:
        return json.load(fh)


def dump_steps(stage_dir, prefix="atoms"):
    steps = []
    for path in glob.glob(os.path.join(stage_dir, "dumps", f"{prefix}.*")):
        m = re.search(rf"{prefix}\.(\d+)\.", os.path.basename(path))
        if m:
            steps.append(int(m.group(1)))
    return sorted(steps)


def dump_path(stage_dir, step, prefix="atoms"):
    found = glob.glob(os.path.join(stage_dir, "dumps", f"{prefix}.{step}.*"))
    if len(found) != 1:
        raise FileNotFoundError(f"{prefix} dump of step {step} in {stage_dir}: {found}")
    return found[0]


def read_text_atoms(path):
    """(timestep, {column: [values]}) of a one-frame text dump custom file."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    step = int(lines[1])
    natoms = int(lines[3])
    head = lines[8].split()[2:]
    rows = [list(map(float, l.split())) for l in lines[9:9 + natoms]]
    assert len(rows) == natoms, f"{path}: {len(rows)} rows, header says {natoms}"
    return step, {name: [r[k] for r in rows] for k, name in enumerate(head)}


def read_binary_atoms(path, columns):
    """Same for a LIGGGHTS 3.8 binary dump (no column names in the file)."""
    with open(path, "rb") as fh:
        data = fh.read()
    step, natoms = struct.unpack_from("<qq", data, 0)
    off = 16 + 4 + 24 + 48
    size_one, nchunk = struct.unpack_from("<ii", data, off)
    off += 8
    values = []
    for _ in range(nchunk):
        (n,) = struct.unpack_from("<i", data, off)
        off += 4
        values += struct.unpack_from(f"<{n}d", data, off)
        off += 8 * n
    assert size_one == len(columns) and len(values) == natoms * size_one
    return step, {c: values[k::size_one] for k, c in enumerate(columns)}


def read_atoms(path, columns=None):
    if path.endswith(".bin"):
        return read_binary_atoms(path, columns)
    return read_text_atoms(path)


def read_local(path):
    """Rows of a one-frame dump local file."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    n = int(lines[3])
    return [list(map(float, l.split())) for l in lines[9:9 + n]]


def read_stl_z(path):
    with open(path) as fh:
        return [float(l.split()[3]) for l in fh if l.strip().startswith("vertex")]


def mean(values):
    return sum(values) / len(values)


def base_z_and_precision(stage_dir, step, meta):
    """Height of the base at a dumped step and the precision of that reading: mean z of
    the base spheres (particles, 17 digits), or of the plane (mesh: the wall contact
    points at 17 digits, or the STL dump's 6 digits when no particle touches it)."""
    if meta["mode"] == "particles":
        _, cols = read_atoms(dump_path(stage_dir, step), meta["atom_columns"])
        return mean([z for z, t in zip(cols["z"], cols["type"]) if t == meta["base_type"]]), 1e-11
    rows = read_local(dump_path(stage_dir, step, "wallcontacts"))
    if rows:
        return mean([r[2] for r in rows]), 1e-11
    return mean(read_stl_z(dump_path(stage_dir, step, "mesh"))), 1e-5


def base_z(stage_dir, step, meta):
    return base_z_and_precision(stage_dir, step, meta)[0]


def expected_displacement(meta, step):
    v = meta["vibration"]
    return v["amplitude"] * math.sin(2 * math.pi * v["freq"] * step * v["dt"])


CHUTEPOST = os.environ.get("VC_CHUTEPOST", os.path.join(REPO, "build", "postproc", "chutepost"))


def profiles(stage_dir, *args, out=None):
    """Run chutepost profiles on a stage; returns the rows of the CSV as dicts of floats."""
    import csv
    out = out or os.path.join(stage_dir, "profiles.csv")
    subprocess.run([CHUTEPOST, "profiles", "--run", stage_dir, "-o", out, *args], check=True,
                   capture_output=True)
    with open(out) as fh:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(fh)]


def weight_above(stage_dir, rows, meta):
    """Plane-averaged weight per area of the flow particles above each bin (normal
    component), from the dumps: sum m g cos(theta) clip((z_i - a) / dz, 0, 1) / (Lx Ly)."""
    cos_t = math.cos(math.radians(meta["theta"]))
    area = meta["box"]["Lx"] * meta["box"]["Ly"]
    steps = dump_steps(stage_dir)
    total = [0.0] * len(rows)
    for s in steps:
        _, c = read_atoms(dump_path(stage_dir, s), meta["atom_columns"])
        flow = [(z - meta["base_top"], m) for z, m, t in zip(c["z"], c["mass"], c["type"])
                if t == meta["flow_type"]]
        for k, row in enumerate(rows):
            a, dz = row["z_lo"], row["z_hi"] - row["z_lo"]
            total[k] += sum(m * cos_t * min(max((z - a) / dz, 0.0), 1.0) for z, m in flow) / area
    return [w / len(steps) for w in total]
