# Hydrostatic tank: still water 0.5 m deep in a 1 m wide tank. After the start-up transient the
# pressure follows p = rho0 g (H - z); the probes sit at several depths on the centre line.
name: still_water
dim: 2
dp: 0.02
domain: {min: [0, 0], max: [1.0, 0.8]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20,
          viscosity: {type: artificial, alpha: 0.1}, density_diffusion: {type: molteni, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 2.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [1.0, 0.5]}}, name: water}
  - {boundary: {tank: {min: [0, 0], max: [1.0, 0.8]}, open: top}, name: tank}
gauges:
  - {type: pressure, name: P_0.40, at: [0.5, 0.10]}
  - {type: pressure, name: P_0.30, at: [0.5, 0.20]}
  - {type: pressure, name: P_0.20, at: [0.5, 0.30]}
  - {type: pressure, name: P_0.10, at: [0.5, 0.40]}
  - {type: height, name: H, at: [0.5]}
  - {type: force, name: F_tank, body: tank}
output:  {dir: out/still_water}
