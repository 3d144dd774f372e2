# 3D dam break impacting a structure (Yeh & Petroff, University of Washington; as in
# Gomez-Gesteira & Dalrymple 2004, the DualSPHysics test and Domínguez et al., "Optimisation and
# SPH tricks", DualSPHysics Users Workshop 2015): a tank of 1.6 x 0.61 x 0.75 m, a water column
# 0.4 m long and 0.3 m high across the tank, and a square column of 0.12 x 0.12 m at
# x = 0.90-1.02 m on the centre line. Its walls stay dynamic (DBC, alpha 0.1, DualSPHysics'
# usual settings): it is tools/bench.py's case, and the speeds in docs/performance.md are measured
# on it. For the water's arrival, mDBC free-slip walls with alpha 0.01 do better at these
# resolutions (cases/validation/spheric2_kleefsman.yaml, whose comment gives the figures); mDBC
# needs the tank's walls to cover the kernel's support, four layers here (the loader refuses two).
name: dambreak3d
dim: 3
dp: 0.01                                  # 173k particles (73k fluid, 100k boundary)
domain: {min: [0, 0, 0], max: [1.6, 0.61, 0.75]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0,
          kernel: wendland, viscosity: {type: artificial, alpha: 0.1},
          density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2, cell: h, precision: f32}
time:    {end: 1.5, output_every: 0.02, gauge_every: 0.005}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [0.4, 0.61, 0.3]}}, name: column}
  - {boundary: {tank: {min: [0, 0, 0], max: [1.6, 0.61, 0.75]}, open: top, layers: 2}, name: tank}
  - {boundary: {box: {min: [0.90, 0.245, 0], max: [1.02, 0.365, 0.75]}}, name: structure}
gauges:
  - {type: front, name: front}
  - {type: force, name: F_structure, body: structure}
  - {type: velocity, name: U1, at: [0.814, 0.305, 0.026]}
  - {type: height, name: H_upstream, at: [0.8, 0.305]}
output:  {dir: out/dambreak3d, frames: true}
