"""Gauges: what a case measures at every `time.gauge_every`, one CSV row each time.

- front: the largest x of the fluid particles (the surge front of a dam break).
- pressure / velocity at a point: kernel interpolation over fluid particles with Shepard
  normalisation, f(x) = sum_b f_b V_b W(x - x_b) / sum_b V_b W(x - x_b), V_b = m_b/rho_b;
  0 where no fluid particle is within 2h. A sensor on a wall is given by its point on the wall
  face and `wall_normal` (towards the fluid). DBC keeps the fluid about 1.5h off a wall, so there
  the probe sits 1.5h along the normal, whatever the resolution (docs/formulation.md). Under mDBC
  the fluid comes to the wall and a pressure sensor reads the face itself: the density that the
  first-order consistent interpolation of the fluid gives there (sph/boundary/mdbc.py's, the walls' own
  rule, exact for a linear field on a half-full kernel), through the equation of state, from the
  fluid in front of the face only: a sensor near an edge of a box does not read the water that
  runs past the edge on the other face, which never touches it. It reads 0 (dry) unless the
  water in front of it, with the walls beside it, is centred within FACE_WET_REACH of it along
  the face (their kernel-weighted mean offset, sum_b V_b W d_b / sum_b V_b W, less its part along
  the normal). On a face under still water that centre lies over the sensor; for a sensor at the
  water's surface it lies 0.41 h below, and for one h/2 above the surface 0.76 h below (the
  Wendland half-kernel), so the sensor reads the fit up to about h/2 above the water (where, in
  still water, the fit errs by rho g h/2 at most), and water that an impact holds off the face,
  in front of the sensor, still reads. Beyond that the first-order fit carries the water's
  gradient on along the face into the air (and Shepard's average, where the fit gives way, the
  top layer's pressure): a sensor 2h above still water read the water below it.
- height along a vertical line: the highest point where the fluid fraction sum_b V_b W passes 0.5,
  sampled every dp/4 and interpolated linearly between samples (the bottom of the line if none).
  A film one particle thick never passes 0.5 (in 3D with Wendland at h = sqrt(3) dp it peaks at
  0.43), so this reads a thin tongue of water as dry until it is two particles thick. With
  `measure: volume`, the line starts 2h below the domain's floor and the gauge reads the fraction
  integrated along it (trapezoids): sum_b V_b times W integrated over the line, the volume of water
  per unit area over the line's foot, which for a film of n layers is n dp whatever n.
- force on a named boundary body: the sum over its particles of the force the fluid exerts on
  them (pressure and viscous terms of the momentum equation, sph/forces.py).
"""

from functools import cached_property

import numpy as np
import taichi as ti

from ..geometry.particles import smoothing_length
from ..sph.cells import BOUNDARY_GROUP, FLUID_GROUP
from ..sph.boundary.mdbc import DET_LIMIT, FirstOrderFit

WALL_PROBE_OFFSET = 1.5  # probe distance from a wall face, in h: where DBC keeps the fluid
FACE_WET_REACH = 0.75  # in h: how far along a face the water in front of a sensor may be centred from it


@ti.data_oriented
class Probes:
    """Kernel sums over fluid neighbours at fixed points: sum V W, sum P V W, sum v V W, and at
    the points on a wall face (those with a non-zero row of `normals`, the face's unit normal
    into the fluid) the first-order consistent system [A | b] of the density (sph/boundary/mdbc.py) over
    the fluid in front of the face, and over the wall particles in front of it sum V W and sum V W d
    (V = m / rho0, the space each stands for; d their offset from the point)."""

    def __init__(self, state, forces, points, normals):
        self.state, self.forces, self.neighbours = state, forces, forces.neighbours
        self.face_fit = FirstOrderFit(state, forces.kernel, forces.neighbours, False, True)
        self.dim = state.dim
        self.count = len(points)
        self.n = max(1, self.count)  # a field needs at least one slot
        self.points = ti.Vector.field(self.dim, state.real, self.n)
        self.weight = ti.field(state.real, self.n)
        self.press = ti.field(state.real, self.n)
        self.vel = ti.Vector.field(self.dim, state.real, self.n)
        self.system = ti.Matrix.field(self.dim + 1, self.dim + 2, state.real, self.n)
        self.walls = ti.Vector.field(self.dim + 1, state.real, self.n)
        self.normal = ti.Vector.field(self.dim, state.real, self.n)
        self.points_np = np.asarray(points, dtype=np.float64).reshape(-1, self.dim)
        if self.count:
            self.points.from_numpy(self.points_np.astype(state.np_real))
            self.normal.from_numpy(np.asarray(normals, dtype=state.np_real).reshape(-1, self.dim))

    @ti.kernel
    def evaluate(self):
        s, f = self.state, self.forces
        for k in range(self.n):
            x = self.points[k]
            sums = ti.Struct(weight=0.0, press=0.0, vel=ti.Vector.zero(s.real, self.dim))
            self.neighbours.around(x, FLUID_GROUP, f.support2, -1, self.fluid_pair, sums)
            self.weight[k], self.press[k], self.vel[k] = sums.weight, sums.press, sums.vel
            normal = self.normal[k]
            if normal.dot(normal) > 0:
                self.system[k] = self.face_fit.system(x, normal, 0.0)
                walls = ti.Struct(normal=normal, sums=ti.Vector.zero(s.real, self.dim + 1))
                self.neighbours.around(x, BOUNDARY_GROUP, f.support2, -1, self.wall_in_front_pair, walls)
                self.walls[k] = walls.sums

    @ti.func
    def fluid_pair(self, group: ti.template(), i, j, r, r2, sums: ti.template()):
        """Fluid particle j's share of sum V W, sum P V W and sum v V W."""
        s, f = self.state, self.forces
        vw = s.mass[j] / s.rho[j] * f.kernel.w(r2)
        sums.weight += vw
        sums.press += vw * f.eos.pressure(s.rho[j])
        sums.vel += vw * s.vel[j]

    @ti.func
    def wall_in_front_pair(self, group: ti.template(), i, j, r, r2, walls: ti.template()):
        """Wall particle j's share of [sum V W, sum V W d] if it is in front of the face (r = -d)."""
        s, f = self.state, self.forces
        if r.dot(walls.normal) < 0:
            vw = s.mass[j] / f.rho0 * f.kernel.w(r2)
            walls.sums[0] += vw
            for p in ti.static(range(self.dim)):
                walls.sums[1 + p] -= vw * r[p]

    def read(self):
        self.evaluate()
        return (self.weight.to_numpy(), self.press.to_numpy(), self.vel.to_numpy(), self.system.to_numpy(),
                self.walls.to_numpy())


class Readings:
    """What the gauges read at one time, each computed at most once (and only if a gauge needs
    it), over all ranks of a multi-process run."""

    def __init__(self, sim, bodies=None):
        self.sim = sim
        if bodies is not None:  # the forces are in the bodies' report already
            self.body_forces = {k: bodies[name]["force"] for k, name in sim.body_names.items()}

    @cached_property
    def probe(self):
        return self.sim.probe_sums()

    @cached_property
    def body_forces(self):
        return self.sim.boundary_forces()

    @cached_property
    def front(self):
        return self.sim.front()


class Gauge:
    """One gauge: its CSV columns and, from the probe sums and a snapshot, its values."""

    def __init__(self, spec, columns):
        self.name, self.type, self.columns = spec.name, spec.type, columns
        self.points = np.zeros((0, 0))  # probe points, if the gauge needs any
        self.first = 0  # index of its first point in the shared probe list
        self.face_normal = None  # the wall's normal, for a pressure sensor that reads the wall face itself (mDBC)


class FrontGauge(Gauge):
    def __init__(self, spec, case):
        super().__init__(spec, [spec.name])

    def values(self, readings):
        return [readings.front]


class PointGauge(Gauge):
    def __init__(self, spec, case):
        axes = "xyz"[:case.dim]
        cols = [spec.name] if spec.type == "pressure" else [f"{spec.name}_{a}" for a in axes]
        super().__init__(spec, cols)
        self.points = np.asarray([spec.at])
        on_wall = spec.wall_normal is not None
        if on_wall and spec.type == "pressure" and case.physics.mirror_nodes:
            self.face_normal = np.asarray(spec.wall_normal, dtype=np.float64)
            self.reach = FACE_WET_REACH * smoothing_length(case)
        elif on_wall:
            self.points = self.points + WALL_PROBE_OFFSET * smoothing_length(case) * np.asarray(spec.wall_normal)

    def values(self, readings):
        weight, press, vel, system, walls = (a[self.first] for a in readings.probe)
        if self.face_normal is not None:
            wet = system[0, 0] > 0 and offset_along_face(system, walls, self.face_normal) <= self.reach
            return [float(readings.sim.params.pressure(face_density(system))) if wet else 0.0]
        if weight <= 0:
            return [0.0] * len(self.columns)
        return [press / weight] if self.type == "pressure" else list(vel / weight)


def offset_along_face(system, walls, normal):
    """How far along the face from a sensor the water in front of it and the walls beside it are
    centred: their kernel-weighted mean offset (the water's sums are the first row of its
    first-order system [A | b], the walls' those of `walls`: sum V W, sum V W d), less its part
    along the face's `normal`."""
    dim = len(normal)
    centre = (system[0, 1:dim + 1] + walls[1:]) / (system[0, 0] + walls[0])
    n = normal / np.linalg.norm(normal)
    return float(np.linalg.norm(centre - centre.dot(n) * n))


def face_density(system):
    """The density at a sensor on the wall face from the first-order system [A | b] summed there
    (sph/boundary/mdbc.py's rule: Shepard where A is near singular)."""
    a, b = system[:, :-1].astype(np.float64), system[:, -1].astype(np.float64)
    if abs(np.linalg.det(a)) >= DET_LIMIT:
        return float(np.linalg.solve(a, b)[0])
    return float(b[0] / a[0, 0])


class HeightGauge(Gauge):
    def __init__(self, spec, case):
        super().__init__(spec, [spec.name])
        v = case.dim - 1
        self.by_volume = spec.measure == "volume"
        below = 2 * smoothing_length(case) if self.by_volume else 0.0
        self.z, self.points = vertical_line(case, spec.at, case.domain.min[v] - below)

    def values(self, readings):
        frac = readings.probe[0][self.first:self.first + len(self.z)]
        if self.by_volume:
            return [float(np.sum(0.5 * (frac[1:] + frac[:-1]) * np.diff(self.z)))]
        return [surface_height(self.z, frac)]


def vertical_line(case, at, foot):
    """(z, points) of a height gauge's line over `at` (x, or x and y in 3D), from `foot` to the
    domain's top every dp/4."""
    z = np.arange(foot, case.domain.max[case.dim - 1] + 0.125 * case.dp, 0.25 * case.dp)
    return z, np.column_stack([np.tile(at, (len(z), 1)), z])


def surface_height(z, fraction, level=0.5):
    """Highest z where `fraction` (sampled at increasing z) crosses `level` from above."""
    wet = np.nonzero(fraction >= level)[0]
    if len(wet) == 0:
        return float(z[0])
    k = wet[-1]
    if k == len(z) - 1:
        return float(z[k])
    f0, f1 = fraction[k], fraction[k + 1]
    return float(z[k] + (f0 - level) / (f0 - f1) * (z[k + 1] - z[k]))


class ForceGauge(Gauge):
    def __init__(self, spec, case):
        super().__init__(spec, [f"{spec.name}_{a}" for a in "xyz"[:case.dim]])
        self.body_index = next(i for i, b in enumerate(case.geometry) if b.name == spec.body)

    def values(self, readings):
        force = readings.body_forces.get(self.body_index)
        return list(force) if force is not None else [0.0] * len(self.columns)


GAUGE_TYPES = {"front": FrontGauge, "pressure": PointGauge, "velocity": PointGauge,
               "height": HeightGauge, "force": ForceGauge}


def make_gauges(case):
    """The case's gauges, their probe points laid end to end in one list, and for each point on a
    wall face (a pressure sensor under mDBC) the face's normal (zero for the other points)."""
    gauges = [GAUGE_TYPES[spec.type](spec, case) for spec in case.gauges]
    first = 0
    for g in gauges:
        g.first = first
        first += len(g.points)
    points = [p for g in gauges for p in g.points]
    normals = [np.zeros(case.dim) if g.face_normal is None else g.face_normal for g in gauges for _ in g.points]
    return gauges, np.asarray(points, dtype=np.float64).reshape(-1, case.dim), np.reshape(normals, (-1, case.dim))
