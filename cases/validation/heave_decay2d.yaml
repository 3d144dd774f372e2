# A box let go above its floating position heaves and its motion decays as it radiates waves: a
# 0.3 m x 0.2 m box of density 500 kg/m^3 (Archimedes' draft 0.1 m) in 0.4 m of water, let go from
# rest 2.5 cm above that draft (2.4 cm above where it floats once the level has risen by what it
# displaces). The waves it makes travel 1.5 m each way and die out in damping zones 1.5 m long
# (more than the wavelength at the heave period), so the box heaves as in open water for the 3 s
# of the run: tools/validate.py compares bodies.csv's box_y with linear potential theory
# (taichisph/validation/radiation.py), with dynamic boundaries (the default) and with physics.boundary: mdbc.
# The box's faces lie on the fluid's lattice at dp 0.025 and its halves.
name: heave_decay2d
dim: 2
dp: 0.025
domain: {min: [-3.25, -0.1], max: [3.25, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 3.0, output_every: 0.1, gauge_every: 0.005}
geometry:
  - {boundary: {tank: {min: [-3.15, 0], max: [3.15, 0.7]}, open: top}, name: tank}
  - {fluid: {box: {min: [-3.15, 0], max: [3.15, 0.4]}}, name: water}
  - {floating: {box: {min: [-0.15, 0.325], max: [0.15, 0.525]}}, name: box, density: 500}
damping:
  - {from: [-1.65, 0], to: [-3.15, 0], strength: 10}
  - {from: [1.65, 0], to: [3.15, 0], strength: 10}
output: {dir: out/heave_decay2d, frames: false}
