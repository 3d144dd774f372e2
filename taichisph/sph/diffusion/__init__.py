"""Density diffusion models, one module each (model.py says what a model declares), and their
registry: the case's `physics.density_diffusion.type` -> the model. A new model is a module and
one name in the line below (or, from a script or a test, `MODELS.register(Model)`)."""
from ...config.models import DIFFUSION
from ..registry import Registry
from .fourtakas import Fourtakas
from .model import DiffusionModel
from .molteni import Molteni
from .none import NoDiffusion

MODELS = Registry(DIFFUSION, Molteni, Fourtakas, NoDiffusion)


def make_diffusion(section, *args):
    """The density diffusion model the case's `physics.density_diffusion` section names, built for this run."""
    return MODELS.make(section, *args)


__all__ = ["DiffusionModel", "MODELS", "make_diffusion"]
