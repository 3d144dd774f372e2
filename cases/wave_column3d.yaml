# Regular waves against a vertical cylinder's square stand-in: a 3D flume 0.6 m wide with 0.4 m of
# water, a piston wavemaker (H = 0.08 m, T = 1.2 s, L = 1.94 m by linear theory) at x = 0, a square
# column 0.1 m x 0.1 m at x = 2.5 m on the centre line, piercing the surface, with a force gauge,
# wave gauges before and beside it, and a damping zone over the last wavelength. About 200k
# particles at dp = 0.025 (H/dp = 3.2; for accurate heights use dp <= 0.01): hours on 2 cores.
name: wave_column3d
dim: 3
dp: 0.025
domain: {min: [-0.3, 0, 0], max: [6.0, 0.6, 0.8]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 8.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [6.0, 0.6, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0, 0], max: [6.0, 0.6, 0.8]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.1, 0, 0], max: [0, 0.6, 0.7]}}
    name: paddle
    motion: {type: piston, wave_height: 0.08, period: 1.2, depth: 0.4, ramp: 2}
  - {boundary: {box: {min: [2.45, 0.25, 0], max: [2.55, 0.35, 0.7]}}, name: column}
damping:
  - {from: [4.06, 0, 0], to: [6.0, 0, 0], strength: 10}
gauges:
  - {type: height, name: H_front, at: [1.94, 0.3]}        # one wavelength from the paddle
  - {type: height, name: H_side, at: [2.5, 0.15]}         # beside the column
  - {type: force, name: F_column, body: column}
  - {type: pressure, name: P_front, at: [2.45, 0.3, 0.3], wall_normal: [-1, 0, 0]}
output:  {dir: out/wave_column3d, frame_range: [0, 0.4]}
