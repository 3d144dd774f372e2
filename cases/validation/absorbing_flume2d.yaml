# Active absorption at the paddle (absorb: true): a 2D flume closed by a vertical wall two
# wavelengths from the piston, with no damping zone. The piston makes H = 0.1 m, T = 1.4 s in
# d = 0.4 m (L = 2.39 m); the wall sends the waves back, and without absorption the paddle sends
# them out again: the flume's round trip is four wavelengths, so each return adds to the wave
# the paddle makes and the standing wave grows. Absorbing, the paddle lets the returning wave
# through and keeps making the target. Gauges a quarter wavelength apart at one wavelength split
# the incident wave from the reflected one (Goda & Suzuki 1976); tools/validate.py
# absorbing_flume2d. Water's own (laminar) viscosity and h = 1.5 sqrt(2) dp, as in
# wave_flume2d.yaml. 4.8k fluid particles at dp 0.02.
name: absorbing_flume2d
dim: 2
dp: 0.02
domain: {min: [-0.3, 0], max: [4.78, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 28.0, output_every: 0.5, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [4.78, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [4.78, 0.8]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.12, 0], max: [0, 0.7]}}
    name: paddle
    motion: {type: piston, wave_height: 0.1, period: 1.4, depth: 0.4, ramp: 2, absorb: true}
gauges:
  - {type: height, name: H_a, at: [2.39]}            # one wavelength from the paddle
  - {type: height, name: H_b, at: [2.99]}            # a quarter wavelength on
output:  {dir: out/absorbing_flume2d, frame_range: [0, 0.4], frame_width: 1600}
