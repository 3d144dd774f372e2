# 2D dam break against Lobovsky, Botia-Vera, Castellana, Mas-Soler & Souto-Iglesias (2014),
# J. Fluids Struct. 48:407-434, the H = 300 mm case: a tank 1.61 m long, a water column 0.6 m wide
# and 0.3 m high at x = 0, pressure sensors on the downstream wall (x = 1.61 m) at z = 3, 15, 30 and
# 80 mm (sensors 1-4; sensor 2's data are not shipped). Their results are given as
# T* = t sqrt(g/H) and P* = p/(rho g H); T* = 7 is t = 1.22 s.
name: lobovsky2d
dim: 2
dp: 0.0025                                # 120 particles over the column height: 29k fluid
domain: {min: [0, 0], max: [1.61, 0.6]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0,
          kernel: wendland, viscosity: {type: artificial, alpha: 0.1},
          density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2, precision: f32}
time:    {end: 1.25, output_every: 0.02, gauge_every: 0.0005}
geometry:
  - {fluid: {box: {min: [0, 0], max: [0.6, 0.3]}}, name: column}
  - {boundary: {tank: {min: [0, 0], max: [1.61, 0.6]}, open: top}, name: tank}
gauges:                                   # sensors on the wall face; probes 1.5h into the fluid
  - {type: pressure, name: P1, at: [1.61, 0.003], wall_normal: [-1, 0]}
  - {type: pressure, name: P2, at: [1.61, 0.015], wall_normal: [-1, 0]}
  - {type: pressure, name: P3, at: [1.61, 0.030], wall_normal: [-1, 0]}
  - {type: pressure, name: P4, at: [1.61, 0.080], wall_normal: [-1, 0]}
  - {type: front, name: front}
output:  {dir: out/validation/lobovsky2d, frames: true}
