"""What a wall model is (`physics.boundary`): how a wall particle takes its density, with

- `name`, `doc`: its `physics.boundary` and a line for docs/cases.md, with its paper;
- `mirror_nodes`: whether it reads the fluid at each wall particle's mirror node across the wall
  face (the geometry then places the nodes, geometry/walls.py; a pressure sensor on a wall reads
  the face itself, measure/gauges.py; `physics.wall_velocity` may take the fluid's velocity there);
- `wall_pass(state, forces, integrator)`: the pass before each step's first PI that sets the walls'
  densities, or None (the walls then follow the continuity equation in PI).
"""


class WallModel:
    name, doc, keys, mirror_nodes = "", "", {}, False

    @classmethod
    def wall_pass(cls, state, forces, integrator):
        return None
