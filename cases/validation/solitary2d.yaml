# A solitary wave in a 2D flume: a piston pushes out one wave of height H = 0.04 m in d = 0.2 m of
# still water (H/d = 0.2) by Goring's law (motion type solitary: the paddle moves with the wave's
# own depth-averaged velocity, over a stroke of sqrt(16 H d / 3) = 0.21 m). In the first-order
# theory the wave keeps its shape, H sech^2(kappa (x - c t)), and travels at c = sqrt(g (d + H))
# = 1.534 m/s. Gauges at 10 and 20 depths from the paddle (x = 2 and 4 m) time its crest and read
# its height; the crest passes the second at about 3.9 s, before it meets the far wall.
# Water's own (laminar) viscosity and h = 1.5 sqrt(2) dp, as in wave_flume2d.yaml.
# 44k particles at dp 0.005 (H/dp = 8).
name: solitary2d
dim: 2
dp: 0.005
domain: {min: [-0.3, 0], max: [5.5, 0.4]}
physics: {gravity: [0, -9.81], rho0: 1000, coefsound: 20, hswl: 0.2, coefh: 1.5,
          viscosity: {type: laminar, nu: 1.0e-6}, density_diffusion: {type: fourtakas, delta: 0.1}}
solver:  {integrator: symplectic, cfl: 0.2}
time:    {end: 4.3, output_every: 0.1, gauge_every: 0.005}
geometry:
  - {fluid: {box: {min: [0, 0], max: [5.5, 0.2]}}, name: water}
  - {boundary: {tank: {min: [-0.3, 0], max: [5.5, 0.4]}, open: top}, name: flume}
  - boundary: {box: {min: [-0.05, 0], max: [0, 0.35]}}
    name: paddle
    motion: {type: solitary, wave_height: 0.04, depth: 0.2}
gauges:
  - {type: height, name: H_5d, at: [1.0]}
  - {type: height, name: H_10d, at: [2.0]}
  - {type: height, name: H_20d, at: [4.0]}
  - {type: force, name: F_paddle, body: paddle}
output:  {dir: out/validation/solitary2d, frame_range: [0, 0.3], frame_width: 1600}
