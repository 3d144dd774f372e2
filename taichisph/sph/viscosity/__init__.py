"""Viscosity models, one module each (model.py says what a model declares), and their registry:
the case's `physics.viscosity.type` -> the model. A new model is a module and one entry in
REGISTERED (or, from a script or a test, `register(Model)`)."""
from ...config.models import VISCOSITY
from .artificial import Artificial
from .laminar import Laminar
from .laminar_sps import LaminarSPS
from .model import ViscosityModel

MODELS = {}


def register(model):
    """Make `model` (a ViscosityModel subclass) a choice of physics.viscosity.type, with its keys."""
    VISCOSITY.register(model.name, model.keys, model.doc)
    MODELS[model.name] = model
    return model


REGISTERED = (Artificial, Laminar, LaminarSPS)
for _model in REGISTERED:
    register(_model)


def make_viscosity(section, params, state):
    """The model the case's `physics.viscosity` section names, built for this run."""
    return MODELS[section.type](section, params, state)


__all__ = ["MODELS", "ViscosityModel", "make_viscosity", "register"]
