"""Viscosity models, one module each (model.py says what a model declares), and their registry:
the case's `physics.viscosity.type` -> the model. A new model is a module and one name in
the line below (or, from a script or a test, `MODELS.register(Model)`)."""
from ...config.models import VISCOSITY
from ..registry import Registry
from .artificial import Artificial
from .laminar import Laminar
from .laminar_sps import LaminarSPS
from .model import ViscosityModel

MODELS = Registry(VISCOSITY, Artificial, Laminar, LaminarSPS)


def make_viscosity(section, *args):
    """The viscosity model the case's `physics.viscosity` section names, built for this run."""
    return MODELS.make(section, *args)


__all__ = ["ViscosityModel", "MODELS", "make_viscosity"]
