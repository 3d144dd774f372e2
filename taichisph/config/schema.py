"""The pieces case files are checked with: one Spec per kind of value, each with its default, its
meaning and `describe()`, the values it takes in words (docs/cases.md is generated from them).
No Taichi here; the schema itself is in config/case.py.
"""
from __future__ import annotations

import copy
import math
from types import SimpleNamespace

REQUIRED = object()


class CaseError(ValueError):
    """A case file that cannot be run; the message names the key path, the value and the expectation."""

    def __init__(self, path, value, expected):
        self.path, self.value, self.expected = path, value, expected
        # a long string keeps its head and its tail: a path's file name is at its end
        shown = repr(value) if not isinstance(value, str) or len(value) < 80 else repr(value[:38] + "..." + value[-38:])
        super().__init__(f"case key '{path or '<top>'}': got {shown}, expected {expected}")


def _join(path, key):
    return f"{path}.{key}" if path else str(key)


class Spec:
    """One key's rule: its default (REQUIRED: none), what it means (`doc`), and `describe()`, the
    values it takes in words (the case reference, docs/cases.md, is generated from these)."""

    def __init__(self, default=REQUIRED, doc=""):
        self.default, self.doc = default, doc

    def check(self, value, path, ctx):
        raise NotImplementedError

    def describe(self):
        raise NotImplementedError


class Raw(Spec):
    """Any value, checked later by code that needs more context (geometry shapes, gauge points):
    `values` says in words what it takes, `then` is the spec that checks it, if there is one."""

    def __init__(self, default=REQUIRED, values="", then=None, doc=""):
        super().__init__(default, doc)
        self.values, self.then = values, then

    def check(self, value, path, ctx):
        return value

    def describe(self):
        return self.values


class Number(Spec):
    def __init__(self, default=REQUIRED, low=None, high=None, low_open=False, integer=False, doc=""):
        super().__init__(default, doc)
        self.low, self.high, self.low_open, self.integer = low, high, low_open, integer

    def describe(self):
        kind = "an integer" if self.integer else "a number"
        if self.low is not None:
            kind += f" {'>' if self.low_open else '>='} {self.low}"
        if self.high is not None:
            kind += f"{' and' if self.low is not None else ''} <= {self.high}"
        return kind

    def check(self, value, path, ctx):
        ok_type = isinstance(value, int) if self.integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok_type:
            raise CaseError(path, value, self.describe())
        if not math.isfinite(value):
            raise CaseError(path, value, self.describe() + " (finite)")
        if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
            raise CaseError(path, value, self.describe())
        if self.high is not None and value > self.high:
            raise CaseError(path, value, self.describe())
        return value if self.integer else float(value)


class Choice(Spec):
    def __init__(self, choices, default=REQUIRED, doc=""):
        super().__init__(default, doc)
        self.choices = list(choices)

    def describe(self):
        return ", ".join(f"`{c}`" for c in self.choices)

    def check(self, value, path, ctx):
        if value not in self.choices or isinstance(value, bool):
            raise CaseError(path, value, "one of " + ", ".join(repr(c) for c in self.choices))
        return value


class Text(Spec):
    def describe(self):
        return "text"

    def check(self, value, path, ctx):
        if not isinstance(value, str) or not value.strip():
            raise CaseError(path, value, "a non-empty string")
        return value


class Flag(Spec):
    def describe(self):
        return "`true`, `false`"

    def check(self, value, path, ctx):
        if not isinstance(value, bool):
            raise CaseError(path, value, "true or false")
        return value


class Vector(Spec):
    """A list of `dim` numbers (`offset` shortens it: a vertical line in 3D is given by (x, y))."""

    def __init__(self, default=REQUIRED, offset=0, doc=""):
        super().__init__(default, doc)
        self.offset = offset

    def describe(self):
        return "a list of dim numbers" if not self.offset else f"a list of dim - {self.offset} numbers"

    def check(self, value, path, ctx):
        n = ctx["dim"] - self.offset
        if (not isinstance(value, (list, tuple)) or len(value) != n
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
                       for v in value)):
            raise CaseError(path, value, f"a list of {n} finite numbers (dim is {ctx['dim']})")
        return [float(v) for v in value]


class Box(Spec):
    """{min: [...], max: [...]} with max > min on every axis."""

    def describe(self):
        return "`{min: [...], max: [...]}`, max > min on every axis"

    def check(self, value, path, ctx):
        section = Section({"min": Vector(), "max": Vector()}).check(value, path, ctx)
        for axis, (lo, hi) in enumerate(zip(section.min, section.max)):
            if hi <= lo:
                raise CaseError(_join(path, "max"), section.max,
                                f"max > min on every axis (axis {axis}: {hi} <= {lo})")
        return section


class Axes(Spec):
    """A list of axis names ('x', 'y', 'z') within dim."""

    def describe(self):
        return "a list of axis names (`x`, `y`, `z` in 3D)"

    def check(self, value, path, ctx):
        names = list("xyz"[:ctx["dim"]])
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or any(v not in names for v in items):
            raise CaseError(path, value, "a list of axis names from " + ", ".join(names))
        return sorted(set(items))


class Faces(Spec):
    """Open faces of a tank: 'top', 'none', a face name, or a list of face names."""

    def describe(self):
        return "`none`, a face (`top`, `bottom`, `xmin`, `xmax`, `ymin`, ...) or a list of faces"

    def check(self, value, path, ctx):
        names = face_names(ctx["dim"])
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or any(v not in names and v != "none" for v in items):
            raise CaseError(path, value, "'none' or face names from " + ", ".join(names))
        return sorted({face_alias(v, ctx["dim"]) for v in items if v != "none"})


class Section(Spec):
    """A mapping with known keys; unknown keys are errors (a typo must not be silently ignored)."""

    def __init__(self, fields, default=REQUIRED, doc=""):
        super().__init__(default, doc)
        self.fields = fields

    def describe(self):
        return "a mapping"

    def check(self, value, path, ctx):
        if value is None:
            value = {}
        if not isinstance(value, dict):
            raise CaseError(path, value, "a mapping with keys " + ", ".join(self.fields))
        unknown = [k for k in value if k not in self.fields]
        if unknown:
            raise CaseError(_join(path, unknown[0]), value[unknown[0]],
                            "no such key here; known keys: " + ", ".join(self.fields))
        out = {}
        for key, spec in self.fields.items():
            sub = _join(path, key)
            if key in value and value[key] is not None:
                out[key] = spec.check(value[key], sub, ctx)
            elif spec.default is REQUIRED:
                raise CaseError(sub, None, "a value (this key is required)")
            elif isinstance(spec, Section):
                out[key] = spec.check(copy.deepcopy(spec.default), sub, ctx)  # its own defaults
            else:
                out[key] = spec.default(ctx) if callable(spec.default) else copy.deepcopy(spec.default)
        return SimpleNamespace(**out)


class OneOf(Spec):
    """A mapping that holds exactly one of several keys, each with its own section (a shape)."""

    def __init__(self, options, extra=None, doc=""):
        super().__init__(REQUIRED, doc)
        self.options, self.extra = options, extra or {}

    def describe(self):
        return "a mapping with one shape: " + ", ".join(f"`{k}`" for k in self.options)

    def check(self, value, path, ctx):
        if not isinstance(value, dict):
            raise CaseError(path, value, "a mapping with one of " + ", ".join(self.options))
        chosen = [k for k in self.options if k in value]
        if len(chosen) != 1:
            raise CaseError(path, value, "exactly one of " + ", ".join(self.options))
        kind = chosen[0]
        rest = {k: v for k, v in value.items() if k != kind}
        section = Section(self.extra).check(rest, path, ctx)
        section.kind = kind
        section.shape = self.options[kind].check(value[kind], _join(path, kind), ctx)
        return section


class Grid(Spec):
    """`auto`, or a list of dim whole numbers >= 1 (boxes per axis)."""

    def describe(self):
        return "`auto`, or a list of dim integers >= 1"

    def check(self, value, path, ctx):
        if value == "auto":
            return value
        n = ctx["dim"]
        if (not isinstance(value, (list, tuple)) or len(value) != n
                or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 for v in value)):
            raise CaseError(path, value, f"auto or a list of {n} integers >= 1, boxes per axis (dim is {n})")
        return [int(v) for v in value]


class ListOf(Spec):
    def __init__(self, item, default=REQUIRED, min_items=0, doc=""):
        super().__init__(default, doc)
        self.item, self.min_items = item, min_items

    def describe(self):
        return f"a list (at least {self.min_items} entries)" if self.min_items else "a list"

    def check(self, value, path, ctx):
        if not isinstance(value, list) or len(value) < self.min_items:
            raise CaseError(path, value, f"a list of at least {self.min_items} entries")
        return [self.item.check(v, f"{path}[{i}]", ctx) for i, v in enumerate(value)]


def face_names(dim):
    axes = "xyz"[:dim]
    return [f"{a}{end}" for a in axes for end in ("min", "max")] + ["top", "bottom"]


def face_alias(name, dim):
    vertical = "xyz"[dim - 1]
    return {"top": vertical + "max", "bottom": vertical + "min"}.get(name, name)
