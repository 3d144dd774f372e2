# The comparison case of issue 4: the physics and geometry of DualSPHysics' own 3D dam break example
# (examples/main/01_DamBreak), so that both codes run the same work. Tank 1.6 x 0.67 x 0.4 m with an
# open top (domain 50 % higher), water column 0.4 x 0.67 x 0.3 m at x = 0, a 0.12 x 0.12 m building
# 0.45 m tall at x = 0.9, y = 0.24; walls one particle thick, as DualSPHysics draws them.
# 128k fluid and 42k boundary particles (DualSPHysics: about 128k and 43k).
name: dambreak3d_dsph
dim: 3
dp: 0.0085
domain: {min: [0, 0, 0], max: [1.6, 0.67, 0.6]}
physics: {gravity: [0, 0, -9.81], rho0: 1000, coefsound: 20, coefh: 1.0, kernel: cubic,
          viscosity: {type: artificial, alpha: 0.1}, density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: verlet, verlet_euler_every: 40, cfl: 0.2, precision: f32}
time:    {end: 1.5, output_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0, 0], max: [0.4, 0.67, 0.3]}}, name: column}
  - {boundary: {tank: {min: [0, 0, 0], max: [1.6, 0.67, 0.4]}, open: top, layers: 1}, name: tank}
  - {boundary: {box: {min: [0.9, 0.24, 0], max: [1.02, 0.36, 0.45]}, layers: 1}, name: building}
gauges:
  - {type: force, name: F_building, body: building}
output:  {dir: out/dambreak3d_dsph, frames: true}
