"""ParticleState: the particle data as Taichi fields (SoA), allocated once at capacity.

The live particles are the first `n_live` slots, fluid first: slots [0, n_fluid) are fluid and
[n_fluid, n_live) boundary, an order the neighbour list (sph/cells.py) restores at every step.
`carried` names the fields that the reorder moves with the particles (integrators add theirs):
together with the counts they are the whole particle state, what a checkpoint saves.
"""

import numpy as np
import taichi as ti

from .geometry import BOUNDARY, FLUID


@ti.data_oriented
class ParticleState:
    def __init__(self, particles, real, shifting=False):
        n, dim = particles.n, particles.pos.shape[1]
        self.capacity, self.dim, self.real = n, dim, real
        self.pos = ti.Vector.field(dim, real, n)
        self.vel = ti.Vector.field(dim, real, n)
        self.rho = ti.field(real, n)
        self.mass = ti.field(real, n)
        self.pid = ti.field(ti.i32, n)      # particle id, fixed for the life of a particle
        self.body = ti.field(ti.i32, n)     # geometry entry that made it (gauges, colouring)
        self.acc = ti.Vector.field(dim, real, n)   # PI output: dv/dt without gravity
        self.drho = ti.field(real, n)              # PI output: drho/dt
        self.excluded = ti.field(ti.i32, n)         # set by SU, removed by the next NL
        if shifting:  # PI output for particle shifting: grad C and div r (Lind et al. 2012)
            self.grad_c = ti.Vector.field(dim, real, n)
            self.div_r = ti.field(real, n)
        self.n_live = ti.field(ti.i32, ())
        self.n_fluid = ti.field(ti.i32, ())
        self.carried = {"pos": self.pos, "vel": self.vel, "rho": self.rho, "mass": self.mass,
                        "pid": self.pid, "body": self.body}
        order = np.argsort(particles.kind, kind="stable")  # fluid (0) before boundary (1)
        self.np_real = np_real = np.float64 if real == ti.f64 else np.float32
        self.pos.from_numpy(particles.pos[order].astype(np_real))
        self.vel.from_numpy(particles.vel[order].astype(np_real))
        self.rho.from_numpy(particles.rho[order].astype(np_real))
        self.mass.from_numpy(particles.mass[order].astype(np_real))
        self.pid.from_numpy(np.arange(n, dtype=np.int32)[order])
        self.body.from_numpy(particles.body[order].astype(np.int32))
        self.excluded.fill(0)
        self.n_live[None] = n
        self.n_fluid[None] = particles.n_fluid
        self.n_boundary0 = n - particles.n_fluid

    def add_carried(self, **fields):
        self.carried.update(fields)

    def save(self):
        """The live particle state as numpy arrays (in slot order), with the counts."""
        n_live, n_fluid = self.counts()
        arrays = {name: field.to_numpy()[:n_live] for name, field in self.carried.items()}
        arrays.update(n_live=np.int64(n_live), n_fluid=np.int64(n_fluid))
        return arrays

    def load(self, arrays):
        """Inverse of `save` (the excluded flags are clear: `save` follows a neighbour-list update)."""
        n_live = int(arrays["n_live"])
        for name, field in self.carried.items():
            full = field.to_numpy()
            full[:n_live] = arrays[name]
            field.from_numpy(full)
        self.excluded.fill(0)
        self.n_live[None] = n_live
        self.n_fluid[None] = int(arrays["n_fluid"])

    def counts(self):
        return int(self.n_live[None]), int(self.n_fluid[None])

    def snapshot(self):
        """Live particles as numpy arrays, ordered by particle id: pos, vel, rho, mass, kind, id, body."""
        n_live, n_fluid = self.counts()
        pid = self.pid.to_numpy()[:n_live]
        order = np.argsort(pid, kind="stable")
        kind = np.where(np.arange(n_live) < n_fluid, FLUID, BOUNDARY).astype(np.int32)
        return {
            "pos": self.pos.to_numpy()[:n_live][order],
            "vel": self.vel.to_numpy()[:n_live][order],
            "rho": self.rho.to_numpy()[:n_live][order],
            "mass": self.mass.to_numpy()[:n_live][order],
            "kind": kind[order],
            "id": pid[order],
            "body": self.body.to_numpy()[:n_live][order],
        }
