"""The validation cases as specs (validation/spec.py), by name, in the report's order. A new case
is a `Spec` in one of these modules and a line here."""
from .absorption import ABSORBING_FLUME2D
from .dambreaks import DAMBREAK2D, LOBOVSKY2D, YEH_PETROFF3D
from .exact import HYDROSTATIC, POISEUILLE, STANDING_WAVE, TAYLOR_GREEN
from .floating import FLOATING_BOX2D, FLOATING_BOX_SMALL2D, FLOATING_STILL2D, HEAVE_DECAY2D
from .flumes import IRREGULAR_FLUME2D, WAVE_FLUME2D
from .focused import FOCUSED2D
from .loads import STATIC_LOADS2D, STATIC_LOADS3D
from .second_harmonic import SECOND_HARMONIC2D
from .solitary import SOLITARY2D
from .spheric2 import SPHERIC2, SPHERIC2_SECTION2D, SPHERIC2_STUDY

SPECS = {spec.name: spec for spec in (
    HYDROSTATIC, STATIC_LOADS2D, STATIC_LOADS3D, POISEUILLE, TAYLOR_GREEN, DAMBREAK2D, LOBOVSKY2D, YEH_PETROFF3D, SPHERIC2, SPHERIC2_SECTION2D,
    WAVE_FLUME2D, IRREGULAR_FLUME2D, SOLITARY2D, FOCUSED2D, SECOND_HARMONIC2D, ABSORBING_FLUME2D,
    FLOATING_STILL2D, HEAVE_DECAY2D, FLOATING_BOX2D, FLOATING_BOX_SMALL2D, STANDING_WAVE)}
STUDIES = {"spheric2": SPHERIC2_STUDY}  # validate.py --study: a longer study in place of the case's runs
