# Transient Poiseuille flow between plates (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214):
# plates L = 1 mm apart, nu = 1e-6 m^2/s, body force F = 2e-4 m/s^2 along x, periodic along x.
# Steady u_max = F L^2 / (8 nu) = 2.5e-5 m/s; the series solution gives the transient. The plates
# are four particle layers thick: under mDBC a layer halfway between a plate's two faces would take
# its mirror node across the dry face (tools/validate.py runs it with mDBC no-slip too).
name: poiseuille
dim: 2
dp: 5.0e-5                                # 20 particles across the channel
domain: {min: [0, 0], max: [5.0e-4, 1.0e-3], periodic: [x]}
physics: {gravity: [2.0e-4, 0], rho0: 1000, speed_of_sound: 2.5e-4,   # Mach 0.1 at u_max
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: none}}
solver:  {integrator: symplectic, cfl: 0.2, precision: f64}
time:    {end: 1.0, output_every: 0.1, gauge_every: 0.0225}
geometry:
  - {fluid: {box: {min: [0, 0], max: [5.0e-4, 1.0e-3]}}, name: water}
  - {boundary: {box: {min: [0, -2.0e-4], max: [5.0e-4, 0]}}, name: bottom_plate}     # 4 layers: none
  - {boundary: {box: {min: [0, 1.0e-3], max: [5.0e-4, 1.2e-3]}}, name: top_plate}    # halfway between faces
gauges:
  - {type: velocity, name: U_mid, at: [2.5e-4, 5.0e-4]}
  - {type: velocity, name: U_quarter, at: [2.5e-4, 2.5e-4]}
output:  {dir: out/validation/poiseuille, frames: false}
