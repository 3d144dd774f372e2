"""Open boundaries: inlet and outlet zones (config/open_boundaries.py), after Tafuni et al. 2018
("A versatile algorithm for the treatment of open boundary conditions in smoothed particle
hydrodynamics GPU models", Computer Methods in Applied Mechanics and Engineering 342).

A zone's buffer particles are water to their neighbours (they sort with the fluid and PI treats
them as fluid), but their own state is the zone's: the integrator moves them at their velocity and
keeps their density (sph/integrate.py). Two passes a step:

- `exchange`, before NL: an inlet particle past its zone's inner face becomes fluid, and a new
  buffer particle takes its place `layers` dp behind it (its id `layers` C larger,
  geometry/buffers.py), in the first free slot; a fluid particle behind an outlet's inner face
  becomes that outlet's buffer particle, and one past the outlet's outer face is freed (the sort
  drops it, its slot is free again). Water back behind a wave inlet's inner face, at a height
  where the inlet's own speed points out of the domain, is freed too (a steady inlet's water
  pushed back stays water), and an inlet particle carried back past its box's outer face moves
  `layers` dp forward, to the front of its column (a wave inlet's buffer moves to and fro). The sort that follows puts every particle in its place by
  (cell, x, id), so which thread took which slot leaves no trace. Each zone's surface just in front
  of it (the highest water particle within 2h of its face) is measured on the way.
- `impose`, after NL and before the first PI: an inlet particle takes the zone's velocity along
  the flow (uniform, a profile over the vertical, or a series in time read at the step's start; a
  wave inlet's from its table of the surface eta and the speeds at fractions sigma of the water
  column, with sigma d eta/dt upwards, so that the column stretches with the surface),
  an outlet particle the water's velocity at its mirror image across the inner face (its part
  along the flow); every buffer particle takes the zone's density: `hydrostatic` (`held`), the
  water's density at the mirror image with its pressure shifted by rho0 g (elevation - eta), eta
  the surface measured in front of the zone plus dp/2, so that the level is held without imposing
  a pressure profile SPH's water does not have; `extrapolated`, the water's at the mirror image;
  `constant`, rho0. The values at the mirror image are the first-order consistent fit's over the
  fluid in front of the face (sph/boundary/mdbc.py's), without their gradients: a gradient
  extrapolated across the face feeds back on itself (a pressure falling towards an outlet falls
  further in its buffer, and the channel drains).

The slots never grow: a run holds the capacity planned at its start (driver/particles.py), and a
zone that would make a particle past it stops the run, naming solver.max_particles. Over several
ranks each rank makes and frees its own particles; the solver takes each zone's surface level's
maximum over ranks after `exchange` and refreshes the ghosts after `impose` (driver/solver.py).
"""
import math
from dataclasses import dataclass

import numpy as np
import taichi as ti

from ..geometry.buffers import flow_axis, inlet_columns, inner_face, inward_normal, layered_points, zone_thickness
from .boundary.mdbc import FirstOrderFit
from .series import Series

INLET, OUTLET = 1, 2


@dataclass(frozen=True)
class Zone:
    """What the kernels need of one zone, as plain numbers (a ti.static loop unrolls over zones)."""
    value: int            # the zone field's value of its particles (its index + 1)
    kind: int             # INLET or OUTLET
    axis: int             # the flow's axis
    sign: float           # the inward normal's sign along it
    inner: float          # the inner face's coordinate along the axis
    thickness: float      # the box's size along the axis
    lo: tuple             # the box's corners (an outlet takes the water within its lateral bounds)
    hi: tuple
    shift: float          # an inlet's recycling distance, layers dp
    id_step: int          # an inlet's id increment, layers C
    speed: tuple          # an inlet's (heights, speeds): one pair for a uniform speed
    density: str
    elevation: float
    series: object = None  # an inlet's speed in time, or its waves' (elevation, speeds) (sph/series.py)
    levels: tuple = ()     # a wave inlet's fractions of the water column its speeds are given at
    bed: float = 0.0       # a wave inlet's bed (its box's bottom) and still water depth
    depth: float = 0.0

    @property
    def timed(self):
        return self.series is not None and not self.levels

    @property
    def waves(self):
        return bool(self.levels)

    @property
    def n_levels(self):
        return len(self.levels)


def zones_of(case):
    """The case's zones as Zone records."""
    columns = inlet_columns(case)
    zones = []
    for k, z in enumerate(case.open_boundaries):
        axis, _ = flow_axis(z)
        normal = inward_normal(z, case.dim)
        inlet = z.type == "inlet"
        series, levels, bed = None, (), z.box.min[case.dim - 1]
        if inlet and z.speed[0] == "waves":
            _, times, eta, speeds, levels = z.speed
            series = Series(times, np.column_stack([eta, speeds]))
        if inlet and z.speed[0] == "profile":
            speed = (tuple(z.speed[1]), tuple(z.speed[2]))
        else:
            speed = ((0.0,), (z.speed[1] if inlet and z.speed[0] == "uniform" else 0.0,))
        if inlet and z.speed[0] == "series":
            series = Series(z.speed[1], np.asarray(z.speed[2])[:, None])
        zones.append(Zone(k + 1, INLET if inlet else OUTLET, axis, float(normal[axis]), float(inner_face(z)),
                          float(zone_thickness(z)), tuple(z.box.min), tuple(z.box.max),
                          z.layers * case.dp, z.layers * columns, speed, z.density, float(z.elevation), series,
                          tuple(levels), float(bed), float(z.elevation - bed)))
    return zones


def planned_capacity(case, n, n_fluid):
    """Slots for a run of `n` initial particles (`n_fluid` of them water): solver.max_particles,
    or n and 1.25 times what the inlets bring in by time.end if nothing left (each column brings
    speed / dp particles a second), but no more than the domain holds: its walls and 1.1 times
    its volume over dp^dim (water past the domain is excluded), with the buffers."""
    if case.solver.max_particles is not None:
        return case.solver.max_particles
    inflow, buffers = 0.0, 0
    for z in case.open_boundaries:
        if z.type == "inlet":
            count = layered_points(z, case.dp).shape[1]
            inflow += count * _fastest(z.speed) / case.dp
            buffers += count * z.layers
    plan = n + int(math.ceil(1.25 * inflow * case.time.end)) + buffers
    volume = math.prod(round((hi - lo) / case.dp, 6) for lo, hi in zip(case.domain.min, case.domain.max))
    full = n - n_fluid + int(math.ceil(round(1.1 * volume, 6))) + buffers
    return max(n, min(plan, full))


def _fastest(speed):
    """An inlet's largest speed along its flow, from config/open_boundaries.py's `speed`."""
    if speed[0] == "uniform":
        return speed[1]
    if speed[0] == "waves":
        return float(np.max(speed[3]))
    return max(speed[2])  # a profile's or a series' speeds


@ti.data_oriented
class OpenBoundaries:
    def __init__(self, case, state, params, forces, clock):
        """`forces`: PI (sph/forces.py), whose kernel and neighbour walk the extrapolation shares;
        `clock`: the simulated time on the device (an inlet's speed series is read at it)."""
        self.state, self.p, self.clock = state, params, clock
        self.zones = zones_of(case) if case.open_boundaries else []
        self.active = bool(self.zones)
        self.dim = case.dim
        self.g = max(0.0, -params.gravity[case.dim - 1])
        self.rho0, self.eos_b, self.gamma = params.rho0, params.eos_b, params.gamma
        self.overflow = ti.field(ti.i32, ())
        self.level = ti.field(state.real, max(1, len(self.zones)))  # each zone's surface in front of it, -1e30 if dry
        self.reach = 2.0 * params.h
        self.half_dp = 0.5 * params.dp
        self.fluid_mass = params.rho0 * params.dp ** case.dim
        if any(z.kind == OUTLET or z.density != "constant" for z in self.zones):
            self.fit = FirstOrderFit(state, forces.kernel, forces.neighbours, True, True)

    def exchange(self):
        """The first pass (the module's docstring), before NL."""
        self._exchange(tuple(self.state.carried.values()))

    def overflowed(self):
        """Whether a zone found no free slot for a new particle (one flag read)."""
        return bool(self.overflow[None])

    @ti.kernel
    def _exchange(self, carried: ti.template()):
        s = self.state
        for k in range(self.level.shape[0]):
            self.level[k] = -1e30
        for i in range(s.n_fluid[None]):
            if s.is_ghost(i):
                continue
            zone, p = s.zone[i], s.pos[i]
            for z in ti.static(self.zones):
                depth = (p[z.axis] - z.inner) * z.sign  # > 0 in front of the inner face, in the water
                if zone == 0 and 0 <= depth < self.reach and self.laterally_inside(p, z):
                    ti.atomic_max(self.level[z.value - 1], p[self.dim - 1])  # the surface in front
                if ti.static(z.kind == INLET):
                    if zone == z.value and depth >= 0:
                        s.zone[i] = 0
                        self.spawn(i, z, carried)
                    elif zone == z.value and depth < -z.thickness:  # back past the outer face
                        s.pos[i][z.axis] += z.shift * z.sign  # to the front of its column
                    elif ti.static(z.waves):
                        if zone == 0 and -z.thickness < depth < 0 and self.laterally_inside(p, z):
                            speed, _, _ = self.wave(p[self.dim - 1], z)
                            if speed <= 0:  # water drawn back into the inlet leaves the domain
                                s.excluded[i] = 1
                else:
                    if zone == 0 and depth < 0 and self.laterally_inside(p, z):
                        s.zone[i] = z.value
                        zone = z.value
                    if zone == z.value and depth <= -z.thickness:
                        s.excluded[i] = 1  # freed: the sort drops it (not counted as lost water)
        for _ in range(1):
            if s.n_live[None] > s.capacity:
                s.n_live[None] = s.capacity
                self.overflow[None] = 1

    @ti.func
    def spawn(self, i, z: ti.template(), carried: ti.template()):
        """A new buffer particle of inlet z, a copy of particle i `shift` behind it, in a free slot."""
        s = self.state
        slot = ti.atomic_add(s.n_live[None], 1)
        if slot < s.capacity:
            for field in ti.static(carried):
                field[slot] = field[i]
            s.pos[slot][z.axis] -= z.shift * z.sign
            s.pid[slot] = s.pid[i] + z.id_step
            s.zone[slot] = z.value
            s.role[slot] = 0
            s.excluded[slot] = 0

    @ti.func
    def laterally_inside(self, p, z: ti.template()):
        inside = True
        for a in ti.static(range(self.dim)):
            if ti.static(a != z.axis):
                inside = inside and z.lo[a] <= p[a] <= z.hi[a]
        return inside

    @ti.kernel
    def impose(self):
        """The second pass (the module's docstring), after NL and before the first PI."""
        s = self.state
        for i in range(s.n_fluid[None]):
            zone = s.zone[i]
            if zone == 0 or s.is_ghost(i):
                continue
            p = s.pos[i]
            for z in ti.static(self.zones):
                if zone == z.value:
                    rho, vel = s.rho[i], s.vel[i]
                    if ti.static(z.kind == OUTLET or z.density != "constant"):
                        rho, vel = self.extrapolated(p, z, rho, vel)
                    speed = vel[z.axis]  # an outlet's: the water's, along the flow only
                    surface = z.elevation
                    rise = ti.cast(0.0, s.real)
                    if ti.static(z.kind == INLET and z.waves):
                        speed, rise, surface = self.wave(p[self.dim - 1], z)
                        speed *= z.sign
                        s.mass[i] = self.fluid_mass * (surface - z.bed) / z.depth  # its stretched volume
                    elif ti.static(z.kind == INLET and z.timed):
                        value, _ = z.series.at(self.clock[None])
                        speed = ti.cast(value[0], s.real) * z.sign
                    elif ti.static(z.kind == INLET):
                        speed = self.speed(p[self.dim - 1], z) * z.sign
                    s.vel[i] = ti.Vector.unit(self.dim, z.axis, s.real) * speed \
                        + ti.Vector.unit(self.dim, self.dim - 1, s.real) * rise
                    if ti.static(z.density == "hydrostatic"):
                        rho = self.held(rho, z, surface)
                    elif ti.static(z.density == "constant"):
                        rho = self.rho0
                    s.rho[i] = rho

    @ti.func
    def held(self, rho, z: ti.template(), surface):
        """A zone's hydrostatic density: the water's own `rho` at the mirror image, its pressure
        raised by rho0 g (surface - eta), `surface` its elevation (with a wave inlet's wave on top),
        eta the surface just in front of the zone (the highest
        water particle within 2h of its face, plus dp/2), so that a surface above the elevation
        drains and one below it fills: SPH's own pressure near a free surface and a wall is not
        rho0 g depth (at 10 particles deep, +20 Pa in the top row, -50 Pa at the floor), and
        the formula itself would push the water back from the zone."""
        level = self.level[z.value - 1]
        if level > -1e29:  # water in front of the zone
            pressure = self.eos_b * (ti.pow(rho / self.rho0, self.gamma) - 1.0) \
                + self.rho0 * self.g * (surface - level - self.half_dp)
            rho = self.rho0 * ti.pow(ti.max(1.0 + pressure / self.eos_b, 0.5), 1.0 / self.gamma)
        return rho

    @ti.func
    def speed(self, height, z: ti.template()):
        """An inlet's speed at `height`: linear between its profile's points, constant beyond."""
        heights, speeds = ti.static(z.speed)
        value = speeds[-1]
        if height < heights[0]:
            value = speeds[0]
        for k in ti.static(range(len(heights) - 1)):
            if heights[k] <= height < heights[k + 1]:
                value = speeds[k] + (height - heights[k]) / (heights[k + 1] - heights[k]) * (speeds[k + 1] - speeds[k])
        return value

    @ti.func
    def wave(self, height, z: ti.template()):
        """A wave inlet's (speed along the flow, vertical speed, surface) at `height` now: the
        table's surface eta and speeds at the fractions of the water column, linear in time and
        between the fractions (held beyond them); the column stretches with the surface, so a
        particle a fraction sigma up it rises at sigma d eta / dt."""
        s = self.state
        value, slope = z.series.at(self.clock[None])
        column = z.depth + value[0]
        sigma = ti.min(ti.max((height - z.bed) / column, 0.0), 1.0)
        levels = ti.static(z.levels)
        speed = value[z.n_levels]
        for k in ti.static(range(z.n_levels - 1)):
            if levels[k] <= sigma < levels[k + 1]:
                w = (sigma - levels[k]) / (levels[k + 1] - levels[k])
                speed = value[1 + k] * (1.0 - w) + value[2 + k] * w
        if sigma < levels[0]:
            speed = value[1]
        return ti.cast(speed, s.real), ti.cast(sigma * slope[0], s.real), ti.cast(z.elevation + value[0], s.real)

    @ti.func
    def extrapolated(self, p, z: ti.template(), rho, vel):
        """(density, velocity) of the water at p's mirror image g across zone z's inner face, by
        the first-order fit over the water in front of the face, without their gradients (the
        module's docstring); `rho`, `vel` where no water is near."""
        s = self.state
        behind = -(p[z.axis] - z.inner) * z.sign
        normal = ti.Vector.unit(self.dim, z.axis, s.real) * z.sign
        system = self.fit.system(p + 2.0 * behind * normal, normal, behind)
        return self.fit.solve(system, ti.Vector.zero(s.real, self.dim), rho, vel)
