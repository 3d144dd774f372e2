# A 2D open channel: water 0.1 m deep flows at 0.2 m/s (Froude number 0.2) over a free-slip bed,
# fed by an inlet at x = 0 and drained by an outlet at x = 1 m that holds the surface at 0.1 m.
# The inlet's buffer (4 dp thick, at least the kernel support 2h) moves at the inflow speed and
# its particles join the water as they cross x = 0.04 m; the outlet takes the water past
# x = 0.96 m and frees it at x = 1 m, so the particle slots are reused and never grow.
# Fourtakas' density diffusion: Molteni's would smooth the hydrostatic density of the water that
# has been in the channel longest, against the buffers' (by 4 s the speed is 3 % off and a drift
# grows). docs/open_boundaries.md says how to set zones up and what accuracy to expect.
# coefsound 10: c0 = 9.9 m/s, 50 times the flow and 10 times the long waves' speed (the water's
# density varies by 1 %); the same channel at coefsound 20 holds as well and takes twice as long.
# About 1,300 particles: some 12 seconds on 2 cores per simulated second.
name: open_channel2d
dim: 2
dp: 0.01
domain: {min: [0, 0], max: [1.0, 0.3]}
physics: {gravity: [0, -9.81], hswl: 0.1, coefsound: 10, boundary: mdbc, wall_velocity: free_slip,
          viscosity: {type: artificial, alpha: 0.01}, density_diffusion: {type: fourtakas, delta: 0.1}}
time: {end: 4.0, output_every: 0.1, gauge_every: 0.02}
geometry:
  - {fluid: {box: {min: [0, 0], max: [1.0, 0.1]}, velocity: [0.2, 0]}, name: water}
  - {boundary: {tank: {min: [0, 0], max: [1.0, 0.3]}, open: [xmin, xmax, top]}, name: bed}
open_boundaries:
  - {name: inflow, type: inlet, box: {min: [0, 0], max: [0.04, 0.1]}, flow: +x, velocity: 0.2}
  - {name: outflow, type: outlet, box: {min: [0.96, 0], max: [1.0, 0.3]}, flow: +x, elevation: 0.1}
gauges:
  - {type: height, name: depth_mid, at: [0.5]}
  - {type: velocity, name: U_mid, at: [0.5, 0.05]}
