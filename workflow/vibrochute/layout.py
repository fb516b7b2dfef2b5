"""Where the project's pieces are, and the names of its stages and modes."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DECKS = os.path.join(ROOT, "decks")
SCENES = os.path.join(ROOT, "workflow", "scenes")
PRESETS = os.path.join(ROOT, "workflow", "presets")
STAGES = ("base", "bed", "flow", "vibrate")
MODES = ("particles", "mesh")


# The run tree of workflow/mk/config.mk: RUNS/<scene>-<mode>[-<accuracy>] (SCENE_DIR),
# SCENE_DIR/theta<T>/flow (the NV control) and SCENE_DIR/theta<T>/f<F>-G<G>-n<N>/vibrate (a case).
def scene_dir(runs, scene, mode, accuracy="reference"):
    return os.path.join(runs, f"{scene}-{mode}" + ("" if accuracy == "reference" else f"-{accuracy}"))


def flow_dir(scene_dir, theta):
    return os.path.join(scene_dir, f"theta{theta}", "flow")


def case_dir(scene_dir, theta, freq, gamma, nphase):
    return os.path.join(scene_dir, f"theta{theta}", f"f{freq}-G{gamma}-n{nphase}", "vibrate")


class BadParameter(Exception):
    """A parameter a stage cannot run with: the message names it and what is allowed."""
