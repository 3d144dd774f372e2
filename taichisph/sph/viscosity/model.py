"""What a viscosity model is: the viscous term of the momentum equation, with what it needs.

A model is a class with
- `name`, `doc`: its `physics.viscosity.type` and a line for docs/cases.md, with its paper;
- `keys`: its own keys under `physics.viscosity` ({key: Spec}; a key another model declares is
  taken from that model, config/models.py);
- `stress`: whether it carries a sub-particle stress, tau/rho^2 per fluid particle (`sps_tau`)
  from the strain rate PI measures (`strain`), which PI's pair terms then read and measure;
- `fields(dim)`: the per-particle fields it needs (sph/state.py's ParticleField: carried by the
  sort, sent with the halo);
- `time_step_limit(section, h)`: the largest stable time step it allows [s] (inf: none), and
  `limit_dt(dt)`, the same limit inside the time-step kernel;
- `momentum(...)`: the pair's momentum term with its viscous part (a `ti.func`, below);
- `after_interaction()`: a pass after each PI (the sub-particle stress's update).
It is built from its case section (`section`, the checked keys), the SPH numbers and the state.
"""
import math

import taichi as ti


@ti.data_oriented
class ViscosityModel:
    name, doc, keys, stress = "", "", {}, False

    def __init__(self, section, params, state):
        """The base reads nothing of them; a model takes its keys from `section`."""

    @classmethod
    def fields(cls, dim):
        return ()

    @classmethod
    def time_step_limit(cls, section, h):
        return math.inf

    @ti.func
    def limit_dt(self, dt):
        return dt

    @ti.func
    def momentum(self, prs, r, r2, fac, v_ab, rho_a, rho_b, c_a, mu, mass_b, scale: ti.template()):
        """dv_a/dt from neighbour b: -m_b (prs + Pi_ab) grad_a W_ab plus any viscous term apart from
        the pressure's (prs: the pair's pressure term, (P_a + P_b)/(rho_a rho_b) with any tensile
        correction; grad_a W_ab = fac r; mu = h v_ab.r/(r^2 + eta^2); scale: the factor on
        fluid-wall pairs, 1 between fluid particles). Without viscosity: the pressure alone."""
        return -mass_b * prs * fac * r

    def after_interaction(self):
        """Nothing between one PI and the next."""
