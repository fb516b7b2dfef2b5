"""When an accuracy preset is valid for a case: the rule stated before the comparisons
and checked by them (docs/pipeline.md, "Accuracy presets").

Softer contacts slow the bed's acoustic response: sound crosses a bed of depth H (its
surface above the base's top) in t_sound = H / (d sqrt(kn / m)). A preset with softened
contacts is valid for a vibrated case when t_sound / T <= SOUND_RULE: its bed still
follows the base within a tenth of a period, however much more slowly than the
reference's; else only the reference's contacts are. NV flows have no period: a preset's
NV flow is judged by its measured comparison only. The rule needs the bed's depth from a
reference stage of the same angle and the preset's contacts: those the preset's case ran
with once it has run (its meta.json), before that the reference's kn / soften, so it is
decided before the case runs."""
import math
import os

from .layout import ROOT
from .params import read_vars

SOUND_RULE = 0.1
# The presets compared with the reference by default, fastest first (dt 7.59e-4, 3.16e-4
# and 2.4e-4 t0): a case's choice is the first one valid for it (vibrochute.fast_path).
FASTEST_FIRST = "fast balanced stiff"
PRESETS_DIR = os.path.join(ROOT, "workflow", "presets")


def softening(preset):
    """The preset's contact softening S (kn / S), from workflow/presets/NAME.vars."""
    return float(read_vars(PRESETS_DIR, "accuracy preset", preset).get("soften", 1))


def bed_depth(stage):
    """The bed's depth above the base's top, d: the stage's surface height (bulk.csv's
    surface, already a depth in the frame of the base's top, SPEC 3; not less base_top)."""
    return stage["surface"]


def sound_over_period(bed, kn, freq):
    """t_sound / T of contacts of stiffness kn on a bed (a stage's measures: its surface
    height, base top, diameter and particle mass)."""
    derived = bed["meta"]["derived"]
    t_sound = bed_depth(bed) / (float(derived["diameter"]) * math.sqrt(kn / float(derived["particle_mass"])))
    return t_sound * float(freq)


def stiffness(stage):
    return float(stage["meta"]["derived"]["kn"])


def valid(preset, reference_bed, freq, case=None):
    """(valid, t_sound / T) of a preset for a case at frequency freq: reference_bed a
    reference stage of the case's angle, case the preset's own stage once it has run.
    (None, None) for an NV flow: no rule, the comparison decides."""
    if float(freq) == 0:
        return None, None
    kn = stiffness(case) if case is not None else stiffness(reference_bed) / softening(preset)
    ratio = sound_over_period(reference_bed, kn, freq)
    return (kn == stiffness(reference_bed) or ratio <= SOUND_RULE), ratio
