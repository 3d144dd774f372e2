"""PNG frames rendered off-screen with Taichi's GUI canvas (no display needed).

2D: the particles in the x-y plane, fluid coloured by speed, boundary grey. 3D: a side view (the
projection onto x-z), far particles drawn first so the near side shows; walls outside the domain's
y range (the tank's front and back) are left out so that the water and the structures show. The colour scale is fixed
for the whole run, 0 to sqrt(2 |g| H_swl) (the free-fall speed over the water depth), so frames
compare with each other; a colour bar and the time are drawn on every frame.
"""
from __future__ import annotations

import os

import numpy as np

from . import atomic_path, remove_partials

# A blue-cyan-green-yellow-red ramp (evenly spaced anchors), interpolated linearly.
RAMP = np.array([[48, 18, 160], [30, 120, 230], [20, 200, 200], [110, 220, 60],
                 [250, 200, 30], [220, 40, 20]], dtype=float)
BOUNDARY_GREY = 0x9A9A9A
MARGIN = 0.12  # right-hand share of the image kept for the colour bar


def colours(values, vmax):
    """uint32 0xRRGGBB for each value on the ramp over [0, vmax]."""
    t = np.clip(np.nan_to_num(values) / vmax, 0.0, 1.0) * (len(RAMP) - 1)
    k = np.minimum(t.astype(int), len(RAMP) - 2)
    frac = (t - k)[:, None]
    rgb = (RAMP[k] * (1 - frac) + RAMP[k + 1] * frac).astype(np.uint32)
    return (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]


class FrameWriter:
    def __init__(self, out_dir, name, bounds_lo, bounds_hi, dim, dp, speed_scale, width, depth_range=None):
        self.dir = os.path.join(out_dir, "frames")
        self.name, self.dim, self.dp = name, dim, dp
        self.axes = (0, dim - 1)  # screen x, screen y
        self.lo = np.asarray(bounds_lo)[list(self.axes)]
        self.hi = np.asarray(bounds_hi)[list(self.axes)]
        self.speed_scale = speed_scale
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
        speed = np.linalg.norm(snap["vel"], axis=1)
        radius = max(1.0, 0.5 * self.dp * self.scale)
        order = np.argsort(-pos[:, 1]) if self.dim == 3 else np.arange(len(pos))  # far (large y) first
        solid = order[kind[order] == 1]
        if self.dim == 3 and self.depth_range is not None:
            y = pos[solid, 1]
            solid = solid[(y > self.depth_range[0]) & (y < self.depth_range[1])]
        fluid = order[kind[order] == 0]
        if len(solid):
            gui.circles(self._to_screen(pos[solid]), radius=radius, color=BOUNDARY_GREY)
        if len(fluid):
            gui.circles(self._to_screen(pos[fluid]), radius=radius, color=colours(speed[fluid], self.speed_scale))
        self._colour_bar(gui)
        gui.text(f"{self.name}   t = {time:.4f} s", (0.01, 0.99), font_size=15, color=0x000000)
        file = os.path.join(self.dir, f"{self.name}_{index:06d}.png")
        with atomic_path(file) as tmp:
            gui.show(tmp)

    def _colour_bar(self, gui):
        x0, x1 = 1 - MARGIN + 0.02, 1 - MARGIN + 0.05
        y0, y1 = 0.1, 0.85
        levels = np.linspace(0, 1, 101)
        ys = y0 + levels * (y1 - y0)
        begin = np.column_stack([np.full_like(ys, x0), ys])
        end = np.column_stack([np.full_like(ys, x1), ys])
        gui.lines(begin, end, radius=max(2, self.res[1] * (y1 - y0) / 100), color=colours(levels, 1.0))
        for frac in (0.0, 0.5, 1.0):
            gui.text(f"{frac * self.speed_scale:.2f}", (x1 + 0.01, y0 + frac * (y1 - y0) + 0.015),
                     font_size=13, color=0x000000)
        gui.text("|v| m/s", (x0 - 0.01, y1 + 0.07), font_size=13, color=0x000000)
