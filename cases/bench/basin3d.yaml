# A wide, shallow square basin for multi-process measurements (tools/scaling.py --grids): a tank
# of 1.6 x 1.6 m, water 0.1 m deep, walls one particle thick. Its halo is a whole cross-section of
# the basin for slabs and a box's rim for a grid of boxes (docs/performance.md compares the bytes
# sent per step). 16k fluid and 7k boundary particles at dp 0.025 m.
name: basin3d
dim: 3
dp: 0.025
domain: {min: [0, 0, 0], max: [1.6, 1.6, 0.3]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0, kernel: wendland,
          viscosity: {type: artificial, alpha: 0.1}, density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2, precision: f32}
time:    {end: 1.0, output_every: 0.1}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [1.6, 1.6, 0.1]}}, name: water}
  - {boundary: {tank: {min: [0, 0, 0], max: [1.6, 1.6, 0.3]}, open: top, layers: 1}, name: tank}
output:  {dir: out/basin3d, frames: false}
