"""Families of models in a case: a section whose `type` names one model of the family, beside the
keys each model reads (`physics.viscosity`, `physics.density_diffusion`), or a plain choice
(`physics.boundary`, the wall model).

A family's choices and keys come from the models registered in it: the numerics register each
model (its name, its keys, a line of documentation; a wall model also whether it reads the fluid
at mirror nodes) when they are imported (sph/viscosity/, sph/diffusion/, sph/boundary/), so the
case checks and docs/cases.md know every model while this package imports no numerics. A key
that several models read is declared once and documented with the models that read it.
"""
from __future__ import annotations

import copy

from .schema import Choice, Number, Section


class ModelFamily(Section):
    def __init__(self, default_model, common=None, doc=""):
        """`default_model`: the `type` when the case gives none; `common`: keys every model of the
        family takes (after the models' own)."""
        super().__init__({}, default={}, doc=doc)
        self.default_model = default_model
        self.common = dict(common or {})
        self.models = {}  # name -> the model (its class), in registration order

    def register(self, model):
        """Make `model.name` a choice of `type`, with its `keys` ({key: Spec}) and `doc`."""
        for key, spec in model.keys.items():
            known = self._spec_of(key)
            if known is not None and known is not spec:
                raise ValueError(f"model {model.name!r} declares key {key!r} anew: take the Spec of the "
                                 "model that has it")
        self.models[model.name] = model

    def _spec_of(self, key):
        return next((m.keys[key] for m in self.models.values() if key in m.keys), None)

    @property
    def fields(self):
        """type, then every model's keys (each once, documented with the models that read it),
        then the common keys."""
        choices = ", ".join(f"{name}: {m.doc}" for name, m in self.models.items())
        out = {"type": Choice(list(self.models), self.default_model, doc=choices)}
        for model in self.models.values():
            for key, spec in model.keys.items():
                if key not in out:
                    readers = ", ".join(n for n, m in self.models.items() if key in m.keys)
                    out[key] = _documented(spec, f"{spec.doc} ({readers})")
        return {**out, **self.common}

    @fields.setter
    def fields(self, value):
        """Section.__init__ sets the fields; a family's come from its models."""


def _documented(spec, doc):
    """`spec` with another doc (the Spec itself stays the models')."""
    shown = copy.copy(spec)
    shown.doc = doc
    return shown


class ModelChoice(Choice):
    """A choice among registered models (no keys of their own): each registers its name, its doc
    and what the rest of the case's checks and the geometry need to know of it (`mirror_nodes`)."""

    def __init__(self, default, doc=""):
        super().__init__([], default, doc)
        self.models = {}  # name -> the model (its class)

    def register(self, model):
        self.models[model.name] = model

    @property
    def choices(self):
        return list(self.models)

    @choices.setter
    def choices(self, value):
        """Choice.__init__ sets the choices; a family's come from its models."""

    @property
    def doc(self):
        return self._doc + " (" + "; ".join(f"{name}: {m.doc}" for name, m in self.models.items()) + ")"

    @doc.setter
    def doc(self, value):
        self._doc = value

    def those(self, capability):
        """The names of the models with `capability` true."""
        return [name for name, m in self.models.items() if getattr(m, capability)]


WALLS = ModelChoice("dbc", doc="the wall model: how a wall particle takes its density")
DIFFUSION = ModelFamily("molteni", doc="a diffusive term in the continuity equation")
VISCOSITY = ModelFamily("artificial", doc="the viscous term of the momentum equation", common={
    "boundary_factor": Number(1.0, low=0, doc="viscosity on fluid-wall pairs, x this")})
