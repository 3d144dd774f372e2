"""The boundary bodies as a user sees them: `sim.bodies()` and the columns of bodies.csv.

For every boundary body (fixed, moving or floating): its centre (where its centroid at t = 0 is
now; a floating body's centre of mass), the velocity of that point, its rotation (an angle in 2D,
a 3x3 matrix in 3D), its angular velocity (a number in 2D, a vector in 3D), and the fluid's force
on it and torque about its centre (the momentum equation's pressure and viscous terms on each of
its particles, sph/forces.py, times the particle's mass; the torque sums (x - centre) x f over the
particles; both summed on the device, measure/body_loads.py).
"""
import numpy as np

from ..geometry.roles import names


def columns(case):
    """The bodies.csv columns after time, body by body."""
    axes = "xyz"[:case.dim]
    out = []
    for name in names(case).values():
        out += [f"{name}_{a}" for a in axes] + [f"{name}_v{a}" for a in axes]
        if case.dim == 2:
            out += [f"{name}_angle", f"{name}_omega", f"{name}_F{axes[0]}", f"{name}_F{axes[1]}", f"{name}_T"]
        else:
            out += [f"{name}_R{i}{j}" for i in range(1, 4) for j in range(1, 4)]
            out += [f"{name}_omega_{a}" for a in axes] + [f"{name}_F{a}" for a in axes]
            out += [f"{name}_T{a}" for a in axes]
    return out


def row(case, report):
    """The bodies.csv values of `report` (what sim.bodies() returns), in the order of `columns`."""
    values = []
    for name in names(case).values():
        b = report[name]
        values += list(b["centre"]) + list(b["velocity"])
        if case.dim == 2:
            values += [b["rotation"], b["omega"], *b["force"], b["torque"]]
        else:
            values += list(np.asarray(b["rotation"]).ravel()) + list(b["omega"]) + list(b["force"])
            values += list(b["torque"])
    return [float(v) for v in values]
