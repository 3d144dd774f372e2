# Loads in still water, the exact ones, in 3D (docs/loads.md; static_loads2d.yaml is the same in
# section): water 0.48 m deep in a tank 1.8 m x 0.56 m whose wall at x < 0 (its edges beyond the
# floor's and the side walls' faces included) is a body of its own, for the thrust rho g d^2 W / 2;
# a box 0.24 m x 0.16 m x 0.12 m fixed under water (its buoyancy rho g V), the same box as a floating
# body locked in place, and a box 0.4 m x 0.32 m x 0.24 m of density 500, free, placed at its
# Archimedes draft of 0.12 m. Every size is a whole number of dp at 0.04 and 0.02 m.
name: static_loads3d
dim: 3
dp: 0.04                                  # 12 particles over the depth: 7.6k fluid, 31k in all
domain: {min: [-0.3, -0.3, -0.3], max: [2.1, 0.86, 1.0]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20,
          viscosity: {type: artificial, alpha: 0.1}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 1.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {boundary: {tank: {min: [0, 0, 0], max: [1.8, 0.56, 0.8]}, open: [top, xmin], layers: 4}, name: tank}
  - {fluid: {box: {min: [0, 0, 0], max: [1.8, 0.56, 0.48]}}, name: water}
  - {boundary: {box: {min: [-0.16, -0.16, -0.16], max: [0, 0.72, 0.8]}}, name: wall}
  - {boundary: {box: {min: [0.32, 0.2, 0.2], max: [0.56, 0.36, 0.32]}}, name: box}
  - {floating: {box: {min: [0.72, 0.2, 0.2], max: [0.96, 0.36, 0.32]}}, name: held, density: 1000,
     constraints: {translate: [], rotate: []}}
  - {floating: {box: {min: [1.2, 0.12, 0.36], max: [1.6, 0.44, 0.6]}}, name: light, density: 500}
gauges:
  - {type: force, name: F_wall, body: wall}
  - {type: force, name: F_box, body: box}
output:  {dir: out/validation/static_loads3d, frames: false}
