"""Density diffusion models, one module each (model.py says what a model declares), and their
registry: the case's `physics.density_diffusion.type` -> the model. A new model is a module and
one entry in REGISTERED (or, from a script or a test, `register(Model)`)."""
from ...config.models import DIFFUSION
from .fourtakas import Fourtakas
from .model import DiffusionModel
from .molteni import Molteni
from .none import NoDiffusion

MODELS = {}


def register(model):
    """Make `model` (a DiffusionModel subclass) a choice of physics.density_diffusion.type."""
    DIFFUSION.register(model.name, model.keys, model.doc)
    MODELS[model.name] = model
    return model


REGISTERED = (Molteni, Fourtakas, NoDiffusion)
for _model in REGISTERED:
    register(_model)


def make_diffusion(section, params, real):
    """The model the case's `physics.density_diffusion` section names, built for this run."""
    return MODELS[section.type](section, params, real)


__all__ = ["DiffusionModel", "MODELS", "make_diffusion", "register"]
