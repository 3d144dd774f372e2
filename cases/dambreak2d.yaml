# 2D dam break: a water column L = 1 m wide and 2L high collapses in a 4 m x 3 m tank
# (Koshizuka & Oka 1996; Martin & Moyce 1952 for n^2 = 2). The surge front is the `front` gauge.
name: dambreak2d
dim: 2
dp: 0.02                                  # initial particle spacing [m]: 5k fluid particles, about 2 minutes on 2 cores;
                                          # --set dp=0.01 for the published comparisons (20k, 4x the particles, 2x the steps)
domain: {min: [0, 0], max: [4.0, 3.0]}    # fluid particles leaving it are excluded
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0,
          kernel: wendland, viscosity: {type: artificial, alpha: 0.1},
          density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2, cell: h, arch: auto, threads: 0, precision: f32}
time:    {end: 1.0, output_every: 0.02}
geometry:
  - {fluid: {box: {min: [0, 0], max: [1, 2]}}, name: column}
  - {boundary: {tank: {min: [0, 0], max: [4, 3]}, open: top}, name: tank}
  - {boundary: {box: {min: [2.0, 0], max: [2.2, 0.2]}}, name: obstacle}
gauges:
  - {type: front, name: front}                    # largest x of fluid particles
  - {type: pressure, name: P1, at: [4.0, 0.05], wall_normal: [-1, 0]}  # a sensor on the right wall
  - {type: height, name: H1, at: [3.0]}           # free-surface height along x = 3 m
  - {type: force, name: F_obstacle, body: obstacle}
output:  {dir: out/dambreak2d, vtk: true, hdf5: true, frames: true}
