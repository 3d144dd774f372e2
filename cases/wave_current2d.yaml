# Waves on a current: the waves of cases/wave_inlet2d.yaml (H = 0.1 m, T = 1.4 s, d = 0.4 m) made
# by an inlet on a current of 0.2 m/s that flows through the flume and out at its far end. On the
# current the same period makes a longer wave, L = 2.75 m (Doppler: (omega - k U)^2 = g k tanh kd;
# 2.39 m in still water), whose orbital velocities are the ones seen from the moving water. The
# inlet's table carries the current and the wave; the water starts at the current's speed; the
# damping zone relaxes the water towards the current (`velocity`), so it takes the waves out and
# lets the current through, to the outlet that holds the surface at 0.4 m and frees the water.
# `python tools/open_flow.py current` measures the mean flow halfway and the heights at one and
# two wavelengths (docs/open_boundaries.md). About 14k particles: some 25 minutes on 2 cores to
# t = 12 s.
name: wave_current2d
dim: 2
dp: 0.02
domain: {min: [0, 0], max: [9.0, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5, boundary: mdbc,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 12.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [9.0, 0.4]}, velocity: [0.2, 0]}, name: water}
  - {boundary: {tank: {min: [0, 0], max: [9.0, 0.8]}, open: [xmin, xmax, top]}, name: flume}
open_boundaries:
  - name: waves
    type: inlet
    box: {min: [0, 0], max: [0.1, 0.6]}
    flow: +x
    elevation: 0.4
    velocity: {waves: {height: 0.1, period: 1.4, ramp: 2, current: 0.2}}
  - {name: outflow, type: outlet, box: {min: [8.9, 0], max: [9.0, 0.8]}, flow: +x, elevation: 0.4}
damping:
  - {from: [6.2, 0], to: [8.6, 0], strength: 10, velocity: [0.2, 0]}
gauges:
  - {type: height, name: H_1L, at: [2.85]}
  - {type: height, name: H_2L, at: [5.59]}
  - {type: height, name: H_inlet, at: [0.3]}
  - {type: velocity, name: U_mid, at: [2.85, 0.2]}
output:  {dir: out/wave_current2d, frame_range: [0, 0.4], frame_width: 1600}
