"""No density diffusion: the continuity equation alone."""
from .model import DiffusionModel


class NoDiffusion(DiffusionModel):
    name = "none"
    doc = "none"
