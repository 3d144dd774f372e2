# Second-order wave generation in a 2D flume: a piston making H = 0.1 m, T = 1.6 s in d = 0.4 m
# (L = 2.84 m, kd = 0.89, Ursell number 13) driven to first order (order: 1) sheds, besides the
# wave and its bound second harmonic, a free wave at twice its frequency (L = 0.99 m, group
# velocity 0.66 m/s), which Madsen's second-order stroke (order: 2) suppresses. Gauges every 0.1 m
# from 0.5 to 2.1 m (half the 3.25 m over which the free and bound harmonics beat) split the two
# (tools/validate.py second_harmonic2d); the free one reaches the last gauge at 6.4 s, once the
# two-period ramp is over, and the waves die out in a damping zone from 2.6 m to the end, 1.3
# wavelengths long (0.85 wavelengths reflected 5 % of the wave, whose beat with the incident one
# the fit then read as free harmonic; this one reflects 1 %). Water's own (laminar) viscosity and
# h = 1.5 sqrt(2) dp, as in wave_flume2d.yaml. 6.2k fluid particles at dp 0.02.
name: second_harmonic2d
dim: 2
dp: 0.02
domain: {min: [-0.3, 0], max: [6.2, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 11.2, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [6.2, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [6.2, 0.8]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.12, 0], max: [0, 0.7]}}
    name: paddle
    motion: {type: piston, wave_height: 0.1, period: 1.6, depth: 0.4, ramp: 2, order: 2}
damping:
  - {from: [2.6, 0], to: [6.2, 0], strength: 10}
gauges:
  - {type: height, name: x050, at: [0.5]}
  - {type: height, name: x060, at: [0.6]}
  - {type: height, name: x070, at: [0.7]}
  - {type: height, name: x080, at: [0.8]}
  - {type: height, name: x090, at: [0.9]}
  - {type: height, name: x100, at: [1.0]}
  - {type: height, name: x110, at: [1.1]}
  - {type: height, name: x120, at: [1.2]}
  - {type: height, name: x130, at: [1.3]}
  - {type: height, name: x140, at: [1.4]}
  - {type: height, name: x150, at: [1.5]}
  - {type: height, name: x160, at: [1.6]}
  - {type: height, name: x170, at: [1.7]}
  - {type: height, name: x180, at: [1.8]}
  - {type: height, name: x190, at: [1.9]}
  - {type: height, name: x200, at: [2.0]}
  - {type: height, name: x210, at: [2.1]}
  - {type: force, name: F_paddle, body: paddle}
output:  {dir: out/validation/second_harmonic2d, frame_range: [0, 0.4], frame_width: 1600}
