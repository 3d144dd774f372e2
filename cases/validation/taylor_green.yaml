# Taylor-Green vortex in a periodic unit box, U = 1 m/s, Re = U L / nu = 100:
# u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x) cos(2 pi y), p = -rho U^2/4 (cos 4 pi x + cos 4 pi y);
# max|u|(t) = U exp(-8 pi^2 t / Re). A box holds one velocity, so the vortex is set from Python
# (sim.set_fluid; tests/test_taylor_green.py). Plain WCSPH loses the vortex to particle clumping
# by t = 0.2; particle shifting keeps the particles spread (here strongly: no free surface).
name: taylor_green
dim: 2
dp: 0.02                                  # 50 x 50 particles
domain: {min: [0, 0], max: [1, 1], periodic: [x, y]}
physics: {gravity: [0, 0], rho0: 1000, speed_of_sound: 10,     # Mach 0.1
          viscosity: {type: laminar, nu: 0.01}, density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2, precision: f64, shifting: {coef: -50}}
time:    {end: 1.0, output_every: 0.1}
geometry:
  - {fluid: {box: {min: [0, 0], max: [1, 1]}}, name: water}
output:  {dir: out/validation/taylor_green, frames: false}
