# Loads in still water, the exact ones (docs/loads.md): water 0.48 m deep in a tank 2 m long whose
# left wall (x < 0, its corner under the floor's face included) is a body of its own, so that its
# force gauge reads the thrust rho g d^2 / 2 per metre; a box 0.24 m x 0.12 m fixed under water,
# whose force gauge reads its buoyancy rho g V; and the same box as a floating body locked in
# place (constraints: no axis free), which reports the load it feels (bodies.csv); and a box
# 0.4 m x 0.24 m of density 500, free, placed at its Archimedes draft of 0.12 m (validation spec
# static_loads2d also drops it from 4 cm higher). Every size is a whole number of dp at 0.04, 0.02
# and 0.01 m, so each solid's faces lie where the water meets it.
name: static_loads2d
dim: 2
dp: 0.04                                  # 12 particles over the depth, 3 over the box's height
domain: {min: [-0.3, -0.3], max: [2.3, 1.0]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20,
          viscosity: {type: artificial, alpha: 0.1}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 1.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {boundary: {tank: {min: [0, 0], max: [2.0, 0.8]}, open: [top, xmin], layers: 4}, name: tank}
  - {fluid: {box: {min: [0, 0], max: [2.0, 0.48]}}, name: water}
  - {boundary: {box: {min: [-0.16, -0.16], max: [0, 0.8]}}, name: wall}
  - {boundary: {box: {min: [0.32, 0.2], max: [0.56, 0.32]}}, name: box}
  - {floating: {box: {min: [0.84, 0.2], max: [1.08, 0.32]}}, name: held, density: 1000,
     constraints: {translate: [], rotate: []}}
  - {floating: {box: {min: [1.36, 0.36], max: [1.76, 0.6]}}, name: light, density: 500}
gauges:
  - {type: force, name: F_wall, body: wall}
  - {type: force, name: F_box, body: box}
  - {type: height, name: H, at: [0.7]}
output:  {dir: out/validation/static_loads2d, frames: false}
