# A floating box in regular waves, the set-up of Ren et al. (2015): a 0.3 m x 0.2 m box of density
# 500 kg/m^3 (it floats with a 0.1 m draft) in 0.4 m of water, waves of H = 0.1 m and T = 1.2 s
# (L = 1.93 m, linear theory) from a piston; a damping zone one wavelength long at the far end.
# The box is free: bodies.csv holds its surge (box_x), heave (box_y) and roll (box_angle) with the
# water's force and torque on it. Its faces lie on the fluid's lattice (multiples of dp), so the
# water starts one particle spacing from its particles, as from any wall. h = 1.5 sqrt(2) dp, as in
# wave_flume2d.yaml: a smaller h damps the waves on their way to the box. Modified dynamic
# boundaries (mDBC) on the walls and the box: under dynamic ones a box let go in still water heaves
# back some 25 % less per swing than linear potential theory says, under mDBC as it says
# (tools/validate.py heave_decay2d), and the flume's waves reach the box 3 % low under mDBC, 6 %
# under DBC. In these steep waves the box heaves 16-17 % less than linear theory's response to the
# wave at its place under either (floating_box2d); in waves of H = 0.04 m (H/L 0.02) within 4.4 %
# of it under mDBC (floating_box_small2d).
name: floating_box2d
dim: 2
dp: 0.02
domain: {min: [-0.3, 0], max: [8.0, 1.0]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.4, coefh: 1.5, boundary: mdbc,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 12.0, output_every: 0.1, gauge_every: 0.01}
geometry:
  - {fluid: {box: {min: [0, 0], max: [8.0, 0.4]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [8.0, 1.0]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.1, 0], max: [0, 0.8]}}
    name: paddle
    motion: {type: piston, wave_height: 0.1, period: 1.2, depth: 0.4, ramp: 2}
  - floating: {box: {min: [2.34, 0.3], max: [2.64, 0.5]}}
    name: box
    density: 500
damping:
  - {from: [6.0, 0], to: [8.0, 0], strength: 10}
gauges:
  - {type: height, name: H_up, at: [1.5]}          # the incident waves, before the box
  - {type: height, name: H_down, at: [3.5]}        # behind it
  - {type: force, name: F_box, body: box}
output:  {dir: out/floating_box2d, frame_range: [0, 0.4], frame_width: 1600}
