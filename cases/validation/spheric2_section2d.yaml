# SPHERIC test 2's tank in section (Kleefsman et al. 2005; cases/validation/spheric2_kleefsman.yaml): the
# same column (1.228 m long, from x = 1.992 m, 0.55 m deep) released at once in a 2D section of the tank,
# without the box, so that the front and the reservoir's drawdown can be run at resolutions the 3D case
# cannot reach. Before the water meets the box (x = 0.8245 m, about 0.4 s) the 3D flow is this one: the
# column spans the tank's width. Gauges on the lines of H2, H3 and H4 (tools/validate.py spheric2_section2d).
name: spheric2_section2d
dim: 2
dp: 0.01
domain: {min: [0, 0], max: [3.22, 1.5]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0,
          kernel: wendland, viscosity: {type: artificial, alpha: 0.01},
          density_diffusion: {type: fourtakas, delta: 0.1}, boundary: mdbc, wall_velocity: free_slip}
solver:  {integrator: symplectic, cfl: 0.2, precision: f32}
time:    {end: 0.45, output_every: 0.05, gauge_every: 0.001}   # the record's 1 kHz
geometry:
  - {fluid: {box: {min: [1.992, 0], max: [3.22, 0.55]}}, name: water}
  - {boundary: {tank: {min: [0, 0], max: [3.22, 1.0]}, open: top, layers: 4}, name: tank}
gauges:
  - {type: height, name: H2, at: [0.992]}
  - {type: height, name: H3, at: [1.488]}
  - {type: height, name: H4, at: [2.638]}
  - {type: height, name: H2_volume, at: [0.992], measure: volume}
  - {type: height, name: H3_volume, at: [1.488], measure: volume}
  - {type: height, name: H4_volume, at: [2.638], measure: volume}
output:  {dir: out/validation/spheric2_section2d}
