# A focused wave group in a 2D flume: a piston sends out 32 linear waves, their amplitudes in
# proportion to a JONSWAP spectrum (Tp = 1.4 s, gamma 3.3, 0.6-1.8 fp) and their phases set so that
# every crest meets 3 m from the paddle at t = 7 s, where their linear sum is a crest of 0.04 m in
# d = 0.4 m of still water (motion type piston_focused). The slowest component (1.29 Hz, group
# velocity 0.63 m/s) leaves the paddle at 2.25 s, after the ramp (0.7 s). Gauges every 0.1 m from 2.6 to
# 3.4 m find where and when the group focuses and how high its crest is; past the focus the waves
# die out in a damping zone. Water's own (laminar) viscosity and h = 1.5 sqrt(2) dp, as in
# wave_flume2d.yaml. 4.5k fluid particles at dp 0.02 (crest / dp = 2).
name: focused2d
dim: 2
dp: 0.02
domain: {min: [-0.3, 0], max: [4.5, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 7.6, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [4.5, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [4.5, 0.8]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.1, 0], max: [0, 0.7]}}
    name: paddle
    motion: {type: piston_focused, focus_amplitude: 0.04, focus_distance: 3.0, focus_time: 7.0,
             peak_period: 1.4, depth: 0.4, components: 32, frequency_range: [0.6, 1.8], ramp: 0.5}
damping:
  - {from: [3.6, 0], to: [4.5, 0], strength: 10}
gauges:
  - {type: height, name: x260, at: [2.6]}
  - {type: height, name: x270, at: [2.7]}
  - {type: height, name: x280, at: [2.8]}
  - {type: height, name: x290, at: [2.9]}
  - {type: height, name: x300, at: [3.0]}
  - {type: height, name: x310, at: [3.1]}
  - {type: height, name: x320, at: [3.2]}
  - {type: height, name: x330, at: [3.3]}
  - {type: height, name: x340, at: [3.4]}
  - {type: force, name: F_paddle, body: paddle}
output:  {dir: out/validation/focused2d, frame_range: [0, 0.3], frame_width: 1600}
