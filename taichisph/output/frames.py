"""PNG frames rendered off-screen with Taichi's GUI canvas (no display needed).

2D: the particles in the x-y plane, fluid coloured by the chosen field, boundary grey (bodies that
move darker). 3D: a side
view (the projection onto x-z), far particles drawn first so the near side shows; walls outside
the domain's y range (the tank's front and back) are left out so that the water and the
structures show. `output.frame_field` picks the colour: the speed |v| or the pressure on viridis
(perceptually uniform, readable in grey and by colour-blind readers; van der Walt & Smith 2015),
or the vorticity normal to the view on a diverging blue-red map (ColorBrewer RdBu; Harrower &
Brewer 2003), zero white. Each scale is fixed for the whole run so that frames compare with each
other: speed 0 to U = sqrt(2 |g| H_swl) (the free-fall speed over the water depth), pressure 0 to
rho0 |g| H_swl (the hydrostatic pressure at the bottom), vorticity -4 U/H_swl to 4 U/H_swl. A colour
bar and the time are drawn on every frame.
"""
from __future__ import annotations

import math
import os

import numpy as np

from ..config.case import FRAME_FIELDS
from ..files import atomic_path, remove_partials

# Colour maps as evenly spaced anchors, interpolated linearly (sampled from the published maps).
VIRIDIS = np.array([[68, 1, 84], [71, 45, 123], [59, 82, 139], [44, 114, 142], [33, 145, 140],
                    [40, 174, 128], [94, 201, 98], [173, 220, 48], [253, 231, 37]], dtype=float)
BLUE_RED = np.array([[5, 48, 97], [42, 113, 178], [107, 172, 209], [194, 221, 236], [247, 246, 246],
                     [251, 204, 180], [228, 128, 102], [186, 40, 50], [103, 0, 31]], dtype=float)
BOUNDARY_GREY = 0x9A9A9A
MOVING_GREY = 0x4A4A4A  # bodies with a prescribed motion, darker than the fixed walls
MARGIN = 0.12  # right-hand share of the image kept for the colour bar


def colours(values, lo, hi, ramp=VIRIDIS):
    """uint32 0xRRGGBB for each value on `ramp` over [lo, hi] (clipped at both ends)."""
    t = np.clip((np.nan_to_num(values) - lo) / (hi - lo), 0.0, 1.0) * (len(ramp) - 1)
    k = np.minimum(t.astype(int), len(ramp) - 2)
    frac = (t - k)[:, None]
    rgb = np.rint(ramp[k] * (1 - frac) + ramp[k + 1] * frac).astype(np.uint32)
    return (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]


class FrameField:
    """What colours the fluid: the values of a snapshot, their fixed range, the map, the label."""

    def __init__(self, name, dim, gravity, water_height, rho0, value_range=None):
        """`value_range`: [low, high] of the colour scale instead of the field's default."""
        g = math.sqrt(sum(x * x for x in gravity))
        speed = math.sqrt(2 * g * water_height) if g > 0 else 1.0
        self.name, self.dim = name, dim
        self.ramp = BLUE_RED if name == "vorticity" else VIRIDIS
        if name == "speed":
            self.lo, self.hi, self.label = 0.0, speed, "|v| m/s"
        elif name == "pressure":
            self.lo, self.hi, self.label = 0.0, (rho0 * g * water_height if g > 0 else rho0), "p Pa"
        elif name == "vorticity":
            top = 4 * speed / water_height
            self.lo, self.hi, self.label = -top, top, "w_z 1/s" if dim == 2 else "w_y 1/s"
        else:
            raise ValueError(f"unknown frame field {name!r}; expected one of {', '.join(FRAME_FIELDS)}")
        if value_range is not None:
            self.lo, self.hi = (float(v) for v in value_range)

    @property
    def needs_vorticity(self):
        return self.name == "vorticity"

    def values(self, snap):
        if self.name == "speed":
            return np.linalg.norm(snap["vel"], axis=1)
        if self.name == "pressure":
            return snap["press"]
        omega = snap["vorticity"]
        return omega if self.dim == 2 else omega[:, 1]  # the side view looks along y

    def colours(self, values):
        return colours(values, self.lo, self.hi, self.ramp)


class FrameWriter:
    def __init__(self, out_dir, name, bounds_lo, bounds_hi, dim, dp, field, width, depth_range=None,
                 moving=()):
        """`field`: a FrameField, what colours the fluid; `moving`: the geometry indices of the
        bodies that move (drawn darker)."""
        self.moving = np.asarray(list(moving), dtype=np.int64)
        self.dir = os.path.join(out_dir, "frames")
        self.name, self.dim, self.dp, self.field = name, dim, dp, field
        self.axes = (0, dim - 1)  # screen x, screen y
        self.lo = np.asarray(bounds_lo)[list(self.axes)]
        self.hi = np.asarray(bounds_hi)[list(self.axes)]
        self.depth_range = depth_range  # 3D: (y_min, y_max) of the boundary particles to draw
        span = self.hi - self.lo
        plot_w = int(width * (1 - MARGIN))
        self.res = (width, max(64, int(plot_w * span[1] / span[0])))
        self.scale = plot_w / span[0]  # pixels per metre
        self.gui = None

    def start(self):
        self.resume(0, [])

    def resume(self, n_outputs, times):
        """Keep the first n_outputs frames, drop later ones (a resumed run writes them again)."""
        os.makedirs(self.dir, exist_ok=True)
        remove_partials(self.dir)
        for f in os.listdir(self.dir):
            if f.endswith(".png") and int(f[-10:-4]) >= n_outputs:
                os.remove(os.path.join(self.dir, f))

    def _canvas(self):
        import taichi as ti

        if self.gui is None:
            self.gui = ti.GUI(self.name, res=self.res, background_color=0xFFFFFF, show_gui=False)
        return self.gui

    def _to_screen(self, pts):
        w, h = self.res
        xy = (pts[:, list(self.axes)] - self.lo) * self.scale
        return np.column_stack([xy[:, 0] / w, xy[:, 1] / h])

    def write(self, snap, time, index):
        gui = self._canvas()
        gui.clear(0xFFFFFF)
        pos, kind = snap["pos"], snap["kind"]
        values = self.field.values(snap)
        radius = max(1.0, 0.5 * self.dp * self.scale)
        order = np.argsort(-pos[:, 1]) if self.dim == 3 else np.arange(len(pos))  # far (large y) first
        solid = order[kind[order] == 1]
        if self.dim == 3 and self.depth_range is not None:
            y = pos[solid, 1]
            solid = solid[(y > self.depth_range[0]) & (y < self.depth_range[1])]
        fluid = order[kind[order] == 0]
        if len(solid):
            shade = np.where(np.isin(snap["body"][solid], self.moving), MOVING_GREY, BOUNDARY_GREY)
            gui.circles(self._to_screen(pos[solid]), radius=radius, color=shade.astype(np.uint32))
        if len(fluid):
            gui.circles(self._to_screen(pos[fluid]), radius=radius, color=self.field.colours(values[fluid]))
        self._colour_bar(gui)
        gui.text(f"{self.name}   t = {time:.4f} s", (0.01, 0.99), font_size=15, color=0x000000)
        file = os.path.join(self.dir, f"{self.name}_{index:06d}.png")
        with atomic_path(file) as tmp:
            gui.show(tmp)

    def _colour_bar(self, gui):
        x0, x1 = 1 - MARGIN + 0.02, 1 - MARGIN + 0.05
        y0, y1 = 0.1, 0.85
        field = self.field
        levels = np.linspace(field.lo, field.hi, 101)
        ys = y0 + np.linspace(0, 1, 101) * (y1 - y0)
        begin = np.column_stack([np.full_like(ys, x0), ys])
        end = np.column_stack([np.full_like(ys, x1), ys])
        gui.lines(begin, end, radius=max(2, self.res[1] * (y1 - y0) / 100), color=field.colours(levels))
        for frac in (0.0, 0.5, 1.0):
            value = field.lo + frac * (field.hi - field.lo)
            gui.text(f"{value:.3g}", (x1 + 0.01, y0 + frac * (y1 - y0) + 0.015), font_size=13, color=0x000000)
        gui.text(field.label, (x0 - 0.01, y1 + 0.07), font_size=13, color=0x000000)
