# Paper 003, Table 5 (cooperative target at rest),
# free-flying base: the deterministic test case
# (one episode is the case: every run of it is the same episode). 200 steps of 0.1 s;
# capture = ee within 5 cm of the grasp point with no contact before it.
system: capture
description: paper 003, cooperative, free-flying base
guidance: direct+filter
seed: 0
runs: 1
fixed:
  base_mode: free_flying
  target_com: [0.75, 0.0, 0.5]
  target_attitude_deg: [-60.0, 140.0, 180.0]   # ZYX Euler (MATLAB eul2rotm default)
  target_velocity: [0.0, 0.0, 0.0]
  target_omega_deg: [0.0, 0.0, 0.0]
  grasp_point: [0.84, 0.17, 0.81]
  body: {name: body, size: [0.5, 0.5, 0.46], center: [0.0, 0.0, -0.05]}     # target frame
  array: {name: array, size: [0.02, 1.0, 0.4], center: [0.0, -0.75, 0.0]}
randomisation: null
