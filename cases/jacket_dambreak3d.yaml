# A dam break against a model jacket platform from a CAD file: a column of water 0.4 m long and
# 0.3 m high collapses along a tank 1.6 m x 0.6 m and strikes a four-legged jacket (legs and braces
# of cylinders, cases/structures/jacket.stl, written by tools/make_jacket.py) standing on the floor
# 0.63 m downstream. A force gauge on the jacket, wave gauges before and behind it. About 160k
# particles at dp = 0.0125 (the legs' radius is 2 dp): some 12k steps, an hour or more on 2 cores.
# `taichisph check cases/jacket_dambreak3d.yaml --preview jacket.vtu` shows the particles in ParaView.
name: jacket_dambreak3d
dim: 3
dp: 0.0125
domain: {min: [0, 0, 0], max: [1.6, 0.6, 0.75]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.3,
          viscosity: {type: artificial, alpha: 0.05}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 1.5, output_every: 0.02, gauge_every: 0.005}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [0.4, 0.6, 0.3]}}, name: water}
  - {boundary: {tank: {min: [0, 0, 0], max: [1.6, 0.6, 0.75]}, open: top}, name: tank}
  - boundary: {mesh: {file: structures/jacket.stl, transform: {translate: [1.2, 0.3, 0]}}}
    name: jacket
gauges:
  - {type: force, name: F_jacket, body: jacket}
  - {type: height, name: H_before, at: [0.9, 0.3]}
  - {type: height, name: H_behind, at: [1.45, 0.3]}
  - {type: front, name: front}
output:  {dir: out/jacket_dambreak3d, frame_range: [0, 2.4]}
