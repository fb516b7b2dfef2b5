"""When an accuracy preset is valid for a case: the rule stated before the comparisons
and checked by them (docs/pipeline.md, "Accuracy presets").

Softer contacts slow the bed's acoustic response: sound crosses a bed of height H in
t_sound = H / (d sqrt(kn / m)). A preset with softened contacts (kn / S) is valid for a
vibrated case when t_sound / T <= SOUND_RULE, so that the bed follows the base
quasi-statically as the reference's does (its t_sound is shorter still); else only the
reference's contacts are. NV flows have no period: a preset's NV flow is judged by its
measured comparison only. The rule needs the bed's height and the reference's contacts,
taken from a reference stage of the same angle, so it is decided before the preset's
case has run."""
import math
import os

from .layout import ROOT
from .params import read_vars

SOUND_RULE = 0.1
PRESETS_DIR = os.path.join(ROOT, "workflow", "presets")


def softening(preset):
    """The preset's contact softening S (kn / S), from workflow/presets/NAME.vars."""
    return float(read_vars(PRESETS_DIR, "accuracy preset", preset).get("soften", 1))


def sound_over_period(bed, softened, freq):
    """t_sound / T for a bed (a stage's measures: its surface height, its meta.json's kn,
    diameter and particle mass) with its contacts softened by `softened` more."""
    derived = bed["meta"]["derived"]
    kn = float(derived["kn"]) / softened
    t_sound = bed["surface"] / (float(derived["diameter"]) * math.sqrt(kn / float(derived["particle_mass"])))
    return t_sound * float(freq)


def valid(preset, reference_bed, freq):
    """(valid, t_sound / T or None) of a preset for a case at frequency freq, from a
    reference stage of the case's angle (its bed height and the reference's contacts)."""
    s = softening(preset)
    if float(freq) == 0 or s == 1:
        return True, None
    ratio = sound_over_period(reference_bed, s, freq)
    return ratio <= SOUND_RULE, ratio
