# A standing gravity wave in a periodic channel: one wavelength (L = 2.4 m) of water 0.4 m deep
# over a floor, no end walls. It starts flat with linear theory's velocity field at the instant
# the surface passes through still water (references.standing_wave_velocity; tools/validate.py
# standing_wave sets it), amplitude 0.05 m with the crest at x = 1.2 m. Linear theory: period
# 2 pi / sqrt(g k tanh kd) = 1.403 s, and water's own viscosity damps it as exp(-2 nu k^2 t)
# (1.4e-5 /s): the decay the run shows is the method's own dissipation, the part of a wave's loss
# of height along a flume that does not come from the paddle or the beach.
name: standing_wave2d
dim: 2
dp: 0.02
domain: {min: [0, -0.06], max: [2.4, 0.8], periodic: [x]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 4.2, output_every: 0.6, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [2.4, 0.4]}}, name: water}
  - {boundary: {box: {min: [0, -0.06], max: [2.4, 0]}}, name: floor}
gauges:
  - {type: height, name: crest, at: [1.2]}         # an antinode
  - {type: height, name: node, at: [0.6]}
output:  {dir: out/standing_wave2d, frames: false}
