"""The numbers the stages need, derived once from a case (docs/formulation.md): h, c0, B, eta^2, cell size."""

from dataclasses import dataclass

import numpy as np

from ..geometry import particles as geometry
from .viscosity import MODELS as VISCOSITY_MODELS


@dataclass(frozen=True)
class SPHParams:
    dim: int
    dp: float
    h: float
    rho0: float
    gamma: float
    c0: float
    eos_b: float            # Tait B = c0^2 rho0 / gamma
    gravity: tuple
    kernel: str
    viscosity: str          # the viscosity model's name (sph/viscosity/)
    viscous_dt: float       # the largest time step the viscosity model allows (inf: no limit)
    visc_boundary: float    # viscosity factor on fluid-boundary pairs (ViscoBoundFactor)
    boundary: str           # 'dbc' | 'mdbc' (sph/boundary/mdbc.py)
    wall_velocity: str      # 'body' | 'no_slip' | 'free_slip': what mDBC walls show the fluid
    cell_size: float        # 2h or h (times 1 + skin with Verlet lists: the cells cover the list radius)
    cell_reach: int         # neighbour cells each side along an axis: 1 (2h cells) or 2 (h cells)
    cell_order: str         # 'x': by x then id inside a cell; 'id': by id only
    pairs: str              # 'gather' (each particle sums its pairs) or 'symmetric' (each pair once)
    verlet_skin: float      # Verlet list skin [m]; 0: no Verlet lists (cell rows every step)
    verlet_rebuild_every: int  # classic Verlet list period in steps; 0: rebuilt when needed
    block_dim: int          # CUDA block size of the PI loops (0: Taichi's default)
    periodic: tuple         # per axis: True where the domain wraps around
    shift_coef: float       # particle shifting coefficient A (0: off)
    shift_free_surface: float  # div r threshold below which a particle is at the free surface
    cfl: float
    dt_fixed: float | None
    rho_min: float          # fluid density window: outside it a particle is excluded
    rho_max: float

    @property
    def eta2(self):
        return 0.01 * self.h * self.h

    @property
    def dt_min(self):
        """Below this time step the run is unstable (docs/formulation.md: 0.05 h / c0, and at most
        0.05 of the viscosity model's limit, laminar viscosity's 0.125 h^2/nu)."""
        return min(0.05 * self.h / self.c0, 0.05 * self.viscous_dt)

    def pressure(self, rho):
        """Tait equation of state, P = B ((rho/rho0)^gamma - 1), on numpy arrays."""
        return self.eos_b * ((np.asarray(rho, dtype=np.float64) / self.rho0) ** self.gamma - 1.0)


def params_from_case(case):
    phys, solver = case.physics, case.solver
    h = geometry.smoothing_length(case)
    skin = solver.verlet.skin if solver.neighbour_list == "verlet" else 0.0  # a fraction of 2h
    return SPHParams(
        dim=case.dim, dp=case.dp, h=h, rho0=phys.rho0, gamma=phys.gamma,
        c0=geometry.sound_speed(case), eos_b=geometry.eos_stiffness(case),
        gravity=tuple(phys.gravity), kernel=phys.kernel,
        viscosity=phys.viscosity.type, viscous_dt=VISCOSITY_MODELS[phys.viscosity.type].time_step_limit(phys.viscosity, h),
        visc_boundary=phys.viscosity.boundary_factor,
        boundary=phys.boundary,
        wall_velocity=phys.wall_velocity,
        cell_size=(2.0 * h if solver.cell == "2h" else h) * (1 + skin),
        cell_reach=1 if solver.cell == "2h" else 2,
        cell_order=solver.cell_order,
        pairs=solver.pairs,
        verlet_skin=2.0 * h * skin, verlet_rebuild_every=solver.verlet.rebuild_every,
        block_dim=solver.block_dim,
        periodic=tuple("xyz"[a] in case.domain.periodic for a in range(case.dim)),
        shift_coef=solver.shifting.coef, shift_free_surface=solver.shifting.free_surface,
        cfl=solver.cfl, dt_fixed=solver.dt,
        rho_min=0.7 * phys.rho0, rho_max=1.3 * phys.rho0,
    )


def grid_bounds(case, low, high, cell_size):
    """(lo, cells per axis, cell size per axis). The grid covers the domain and every initial
    particle (between `low` and `high`: walls may lie outside the domain), padded by one cell so
    that neighbour rows never need a bounds check on the far side; along a periodic axis it spans
    the period exactly, with cells a little larger than asked so that a whole number of them fits."""
    lo = np.minimum(np.asarray(case.domain.min), low) - cell_size
    hi = np.maximum(np.asarray(case.domain.max), high) + cell_size
    ncell = np.maximum(1, np.ceil((hi - lo) / cell_size).astype(int))
    sizes = np.full(case.dim, float(cell_size))
    for a, name in enumerate("xyz"[:case.dim]):
        if name in case.domain.periodic:
            length = case.domain.max[a] - case.domain.min[a]
            lo[a] = case.domain.min[a]
            ncell[a] = int(np.floor(length / cell_size + 1e-9))
            sizes[a] = length / ncell[a]
    return lo, ncell, sizes
