"""Wall models, one module each (model.py says what a model declares), and their registry: the
case's `physics.boundary` -> the model. A new model is a module and one name in the line below
(or, from a script or a test, `MODELS.register(Model)`)."""
from ...config.models import WALLS
from ..registry import Registry
from .dbc import DynamicBoundaries
from .mdbc import ModifiedDynamicBoundaries
from .model import WallModel

MODELS = Registry(WALLS, DynamicBoundaries, ModifiedDynamicBoundaries)

__all__ = ["MODELS", "WallModel"]
