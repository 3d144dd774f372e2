# Plane Poiseuille flow fed by an inlet and drained by an outlet (no periodic ends): plates
# H = 20 mm apart, nu = 2e-4 m^2/s, a uniform inflow U = 0.01 m/s (Re = U H / nu = 1). Past the
# entrance length (about 0.65 H at Re 1) the profile is u(y) = 6 U (y/H)(1 - y/H); the outlet holds
# zero pressure and the inlet's pressure comes from the water in front of it.
name: poiseuille_open
dim: 2
dp: 0.001                                  # 20 particles across the channel
domain: {min: [0, 0], max: [0.1, 0.02]}
physics: {gravity: [0, 0], rho0: 1000, speed_of_sound: 1.0,
          viscosity: {type: laminar, nu: 2.0e-4}, density_diffusion: {type: none},
          boundary: mdbc, wall_velocity: no_slip}
solver:  {precision: f64}
time:    {end: 1.5, output_every: 0.1}
geometry:
  - {fluid: {box: {min: [0, 0], max: [0.1, 0.02]}, velocity: [0.01, 0]}, name: water}
  - {boundary: {box: {min: [0, -0.004], max: [0.1, 0]}}, name: bottom_plate}
  - {boundary: {box: {min: [0, 0.02], max: [0.1, 0.024]}}, name: top_plate}
open_boundaries:
  - {name: inlet, type: inlet, box: {min: [0, 0], max: [0.004, 0.02]}, flow: +x, velocity: 0.01,
     density: extrapolated}
  - {name: outlet, type: outlet, box: {min: [0.096, 0], max: [0.1, 0.02]}, flow: +x, density: constant}
gauges:
  - {type: velocity, name: U_mid, at: [0.05, 0.01]}
output:  {frames: false, vtk: false, hdf5: false}
