"""What a density diffusion model is: a term of the continuity equation on fluid-fluid pairs
(delta-SPH), with

- `name`, `doc`, `keys`: as a viscosity model's (sph/viscosity/model.py), under
  `physics.density_diffusion`;
- `active`: whether it adds anything (the pair loop leaves the term out otherwise);
- `continuity(rho_a, rho_b, r, r2, fac, volume_b)`: the pair's term of drho_a/dt (a `ti.func`).
It is built from its case section and the SPH numbers and takes the state's real type.
"""
import taichi as ti


@ti.data_oriented
class DiffusionModel:
    name, doc, keys, active = "", "", {}, False

    def __init__(self, section, params, real):
        """The base reads nothing of them; a model takes its keys from `section`."""

    @ti.func
    def continuity(self, rho_a, rho_b, r, r2, fac, volume_b):
        return 0.0
