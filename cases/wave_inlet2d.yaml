# The wave flume of cases/wave_flume2d.yaml with its waves made by an inlet instead of a paddle
# (H = 0.1 m, T = 1.4 s, d = 0.4 m, L = 2.39 m): the inlet's buffer, at the flume's start, moves
# with linear theory's velocity over the water column and rises and falls with its surface, as a
# wave model's output would drive it (docs/open_boundaries.md; `velocity: {waves: {file: ...}}`
# reads such a table, tools/inlet_waves.py writes one from theory). Water that the troughs draw
# back into the buffer leaves the domain; the theory's drift is balanced by a return current, so
# that the flume keeps its water, as a paddle's does. The gauges are the paddle flume's.
# About 11k particles: some 15 minutes on 2 cores to t = 12 s.
name: wave_inlet2d
dim: 2
dp: 0.02
domain: {min: [0, 0], max: [8.0, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5, boundary: mdbc,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 12.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [8.0, 0.4]}}, name: water}
  - {boundary: {tank: {min: [0, 0], max: [8.0, 0.8]}, open: [xmin, top]}, name: flume}
open_boundaries:
  - name: waves
    type: inlet
    box: {min: [0, 0], max: [0.1, 0.6]}
    flow: +x
    elevation: 0.4
    velocity: {waves: {height: 0.1, period: 1.4, ramp: 2}}
damping:
  - {from: [5.6, 0], to: [8.0, 0], strength: 10}
gauges:
  - {type: height, name: H_1L, at: [2.39]}
  - {type: height, name: H_2L, at: [4.79]}
  - {type: height, name: H_a, at: [2.0]}           # a pair L/4 apart for the reflection
  - {type: height, name: H_b, at: [2.6]}           # (two-gauge method, Goda & Suzuki 1976)
  - {type: height, name: H_inlet, at: [0.3]}
output:  {dir: out/wave_inlet2d, frame_range: [0, 0.4], frame_width: 1600}
