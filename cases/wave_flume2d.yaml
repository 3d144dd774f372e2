# A 2D wave flume: a piston wavemaker makes regular waves (H = 0.1 m, T = 1.4 s) in 0.4 m of
# water; they travel down the flume past gauges one and two wavelengths (L = 2.39 m, linear
# theory) from the paddle and die out in a damping zone one wavelength long at the far end.
# bodies.csv holds the paddle's motion and the force of the water on it. Water's own (laminar)
# viscosity: artificial viscosity (alpha = 0.01) takes some 15 % of the height within one
# wavelength at this resolution. h = 1.5 sqrt(2) dp (coefh 1.5): at h = sqrt(2) dp the scheme
# itself damps a wave this steep by some 8 % per wavelength at dp 0.02 (tools/validate.py
# standing_wave), against nothing measurable at coefh 1.5, which costs no more time (its longer
# steps pay for its larger support).
# About 11k particles: some 15 minutes on 2 cores to t = 12 s.
name: wave_flume2d
dim: 2
dp: 0.02
domain: {min: [-0.3, 0], max: [8.0, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 12.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [8.0, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [8.0, 0.8]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.1, 0], max: [0, 0.7]}}
    name: paddle
    motion: {type: piston, wave_height: 0.1, period: 1.4, depth: 0.4, ramp: 2}
damping:
  - {from: [5.6, 0], to: [8.0, 0], strength: 10}
gauges:
  - {type: height, name: H_1L, at: [2.39]}
  - {type: height, name: H_2L, at: [4.79]}
  - {type: height, name: H_a, at: [2.0]}           # a pair L/4 apart for the reflection
  - {type: height, name: H_b, at: [2.6]}           # (two-gauge method, Goda & Suzuki 1976)
  - {type: force, name: F_paddle, body: paddle}
output:  {dir: out/wave_flume2d, frame_range: [0, 0.4], frame_width: 1600}
