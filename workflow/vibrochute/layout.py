"""Where the project's pieces are, and the names of its stages and modes."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DECKS = os.path.join(ROOT, "decks")
SCENES = os.path.join(ROOT, "workflow", "scenes")
PRESETS = os.path.join(ROOT, "workflow", "presets")
STAGES = ("base", "bed", "flow", "vibrate")
MODES = ("particles", "mesh")


class BadParameter(Exception):
    """A parameter a stage cannot run with: the message names it and what is allowed."""
