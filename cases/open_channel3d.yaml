# A 3D open channel: water 0.2 m deep flows at 0.3 m/s (Froude number 0.2) down a channel 1 m long
# and 0.2 m wide with a free-slip bed and side walls, fed by an inlet at x = 0 and drained by an
# outlet at x = 1 m that holds the surface at 0.2 m: the 3D twin of cases/open_channel2d.yaml
# (docs/open_boundaries.md). The inlet's buffer is 4 dp thick (the kernel support 2h = 3.5 dp at
# coefh 1); its 100 columns cover the channel's cross-section.
# Artificial viscosity alpha 0.05 (0.01 in 2D): at 0.01 the 3D lattice's noise stirs the water
# (vertical speeds 10-14 % of the inflow, rows up to 6.6 % off over 1-10 s); at 0.05 vertical
# speeds are 4-6 % and the rows within 2.5 % from 4 s on (docs/open_boundaries.md).
# About 14,000 particles (9,200 of them the walls, mDBC's layers): some 1.5 minutes on 2 cores per
# simulated second.
name: open_channel3d
dim: 3
dp: 0.02
domain: {min: [0, 0, 0], max: [1.0, 0.2, 0.28]}
physics: {gravity: [0, 0, -9.81], hswl: 0.2, coefsound: 10, boundary: mdbc, wall_velocity: free_slip,
          viscosity: {type: artificial, alpha: 0.05}, density_diffusion: {type: fourtakas, delta: 0.1}}
time: {end: 10.0, output_every: 0.5, gauge_every: 0.02}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [1.0, 0.2, 0.2]}, velocity: [0.3, 0, 0]}, name: water}
  - {boundary: {tank: {min: [0, 0, 0], max: [1.0, 0.2, 0.28]}, open: [xmin, xmax, top]}, name: channel}
open_boundaries:
  - {name: inflow, type: inlet, box: {min: [0, 0, 0], max: [0.08, 0.2, 0.2]}, flow: +x, velocity: 0.3}
  - {name: outflow, type: outlet, box: {min: [0.92, 0, 0], max: [1.0, 0.2, 0.28]}, flow: +x, elevation: 0.2}
gauges:
  - {type: height, name: depth_mid, at: [0.5, 0.1]}
  - {type: velocity, name: U_mid, at: [0.5, 0.1, 0.1]}
output: {dir: out/open_channel3d, frame_range: [0, 0.3], frames: false}
