"""What the decks define, read from the decks themselves: they are the one place for
the study's defaults and for the parameter checks.

- defaults(stage): the `variable NAME index VALUE` lines of decks/in.STAGE and the
  decks/lib files it includes (the first definition wins, as in LIGGGHTS);
- derived_names(): names the decks compute (`variable NAME equal ...`): not settable;
- check(stage, params): the deck's own parameter checks, run by LIGGGHTS in check-only
  mode (`-var check_only 1`: the deck stops after its checks, before it reads a
  restart), so that a case is refused before its first stage with the deck's message.
"""
import functools
import os
import re
import subprocess

from .layout import DECKS, MODES, STAGES, BadParameter

INDEX = re.compile(r"^variable\s+(\w+)\s+index\s+(\S+)")
OTHER = re.compile(r"^variable\s+(\w+)\s+(equal|atom|string|format|getenv|file|atomfile|internal)\b")
INCLUDE = re.compile(r"^include\s+\$\{deckdir\}/(\S+)")


def deck_files(stage):
    """decks/in.STAGE and every file it includes (${mode} as each mode), in order."""
    files, todo = [], [os.path.join(DECKS, f"in.{stage}")]
    while todo:
        path = todo.pop(0)
        if path in files or not os.path.exists(path):
            continue
        files.append(path)
        with open(path) as fh:
            for line in fh:
                m = INCLUDE.match(line.strip())
                if m:
                    names = [m.group(1).replace("${mode}", mode) for mode in MODES]
                    todo += [os.path.join(DECKS, n) for n in dict.fromkeys(names)]
    return files


@functools.lru_cache(maxsize=None)
def defaults(stage):
    """{name: default text} of a stage's index variables."""
    out = {}
    for path in deck_files(stage):
        with open(path) as fh:
            for line in fh:
                m = INDEX.match(line.strip())
                if m:
                    out.setdefault(m.group(1), m.group(2))
    return out


@functools.lru_cache(maxsize=None)
def all_defaults():
    """Index variables of every stage, the first stage (base, bed, flow, vibrate) that
    defines a name giving its default (the few that differ, restart_in, restart_every
    and mon_group, are set by stage.py)."""
    out = {}
    for stage in STAGES:
        for k, v in defaults(stage).items():
            out.setdefault(k, v)
    return out


@functools.lru_cache(maxsize=None)
def derived_names():
    """{name: deck file} of the variables the decks compute rather than take."""
    out = {}
    for stage in STAGES:
        for path in deck_files(stage):
            with open(path) as fh:
                for line in fh:
                    m = OTHER.match(line.strip())
                    if m and m.group(1) not in all_defaults():
                        out.setdefault(m.group(1), os.path.relpath(path, os.path.dirname(DECKS)))
    return out


def check(stage, params, liggghts="liggghts"):
    """Run decks/in.STAGE in check-only mode; BadParameter with the deck's VC-ERROR."""
    cmd = [liggghts, "-in", os.path.join(DECKS, f"in.{stage}"), "-log", "none", "-echo", "none",
           "-var", "deckdir", DECKS, "-var", "check_only", "1"]
    for name, value in sorted(params.items()):
        cmd += ["-var", name, str(value)]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=120)
    except FileNotFoundError:
        raise BadParameter(f"cannot start {liggghts} to check the decks' parameters "
                           "(Debian's liggghts, installed by workflow/install-deps.sh)") from None
    lines = res.stdout.splitlines()
    errors = [l.split(":", 1)[1].strip() for l in lines if l.startswith("VC-ERROR")]
    if errors:
        raise BadParameter(errors[0])
    if not any(l.startswith("VC-CHECKED") for l in lines):
        found = [l for l in lines + res.stderr.splitlines() if "ERROR" in l] or lines[-5:]
        raise BadParameter(f"decks/in.{stage} did not finish its parameter checks: "
                           + " ".join(x.strip() for x in found))
