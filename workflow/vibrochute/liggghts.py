"""The one runner of LIGGGHTS and LAMMPS: starts the launcher, forwards Ctrl-C and
SIGTERM to the whole process group, follows the output (a progress line from the thermo
rows, the decks' `VC-META name value` lines, the first `VC-ERROR`, the loop times) and
returns what it saw. Used by every stage (workflow/stage.py) and by the simple-shear
points of workflow/master_curve.py."""
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field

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


@dataclass
class ThermoFormat:
    """How a deck's thermo block starts and what its rows show on the progress line."""
    header: re.Pattern
    note: object  # fields (floats) -> text


# decks/lib/monitor.lig: step time ke_pp vx_mean ovmax atoms
LIGGGHTS_THERMO = ThermoFormat(re.compile(r"^\s*Step\s+time\s+ke_pp"),
                               lambda f: f"KE/N={f[2]:.3g}")
# decks/in.shear.lammps: step time vfrac P tau
SHEAR_THERMO = ThermoFormat(re.compile(r"^\s*Step\s+Time\s+v_vfrac"),
                            lambda f: f"P={f[3]:.4g}")
LOOP_LINE = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")


@dataclass
class RunResult:
    returncode: int
    error: str = None       # the first VC-ERROR line, else the first ERROR of the tail
    saw_thermo: bool = False
    meta: dict = field(default_factory=dict)  # VC-META name -> value (text)
    loop_time_s: float = 0.0
    atom_steps: float = 0.0
    interrupted: int = None  # the signal that stopped it, if one did

    @property
    def failed(self):
        # LAMMPS' `quit` after a VC-ERROR exits 0: an error line is a failure too
        return self.returncode != 0 or self.error is not None


def launcher_env():
    env = dict(os.environ)
    if os.geteuid() == 0:  # OpenMPI refuses root unless told
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def start(cmd, cwd=None):
    try:
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=cwd,
                                env=launcher_env(), text=True, errors="replace",
                                start_new_session=True)
    except FileNotFoundError as exc:
        raise FileNotFoundError(exc.errno, f"cannot start {exc.filename}: expected it on PATH "
                                "(Debian's liggghts, lammps and openmpi-bin, installed by "
                                "workflow/install-deps.sh)", exc.filename) from None


def stop(proc):
    """Terminate a started run's process group and wait for it."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        pass
    proc.wait()


def run(cmd, label, thermo=LIGGGHTS_THERMO, total_key=None, total_of=None, on_thermo=None, cwd=None):
    """Run `cmd` in `cwd` and follow it. The progress total is the VC-META value
    `total_key` (or total_of(meta) once it returns a number); on_thermo(step, printed) is
    called after every thermo row with the VC-META values printed so far (stage.py prunes
    restarts and keeps a running stage's meta.json complete there)."""
    progress = Progress(label)
    result = RunResult(returncode=0)
    interrupted = []
    proc = start(cmd, cwd)

    def forward(signum, _frame):
        interrupted.append(signum)
        try:
            os.killpg(proc.pid, signum)
        except ProcessLookupError:
            pass
    old = {s: signal.signal(s, forward) for s in (signal.SIGINT, signal.SIGTERM)}
    tail, in_thermo = [], False
    try:
        for line in proc.stdout:
            tail = (tail + [line])[-40:]
            if line.startswith("VC-ERROR"):
                result.error = result.error or line.strip()
            elif line.startswith("VC-META "):
                parts = line.split()
                if len(parts) >= 3:
                    result.meta[parts[1]] = " ".join(parts[2:])
                    if parts[1] == total_key:
                        progress.total = int(float(parts[2]))
                    elif total_of and progress.total is None:
                        progress.total = total_of(result.meta)
            elif thermo.header.match(line):
                in_thermo = True
            elif in_thermo:
                in_thermo = follow_thermo(line, thermo, progress, result, on_thermo)
            m = LOOP_LINE.match(line)
            if m:
                result.loop_time_s += float(m.group(1))
                result.atom_steps += float(m.group(3)) * float(m.group(4))
        proc.wait()
    except BaseException:
        # never leave LIGGGHTS running unsupervised in the stage folder
        stop(proc)
        raise
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        progress.done()
    result.returncode = proc.returncode
    if interrupted:
        result.interrupted = interrupted[0]
        result.returncode = -interrupted[0]
        result.error = None
    elif proc.returncode != 0 and result.error is None:
        errors = [l.strip() for l in tail if "ERROR" in l]
        result.error = errors[0] if errors else "".join(tail[-10:]).strip()
    return result


def follow_thermo(line, thermo, progress, result, on_thermo):
    """One row of a thermo block; False when the line ends the block."""
    try:
        fields = [float(x) for x in line.split()]
        step, sim_time = int(fields[0]), fields[1]
        note = thermo.note(fields)
    except (ValueError, IndexError):
        return False
    result.saw_thermo = True
    progress.update(step, sim_time, note)
    if on_thermo:
        on_thermo(step, result.meta)
    return True
