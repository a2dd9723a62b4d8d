# Paper 003, Table 5 (cooperative target at rest),
# free-flying base, randomised around the case
# (episode_loop.tasks.capture Randomisation: CoM +-0.1 m, attitude +-10 deg, grasp point
# +-5 cm on the target's x/y, drift speed 0.05-0.15 m/s and spin 0-1.5 deg/s when drifting;
# draws that start in contact are drawn again). 200 steps of 0.1 s;
# capture = ee within 5 cm of the grasp point with no contact before it.
system: capture
description: paper 003, cooperative, free-flying base, randomised
guidance: direct+filter
seed: 3003
runs: 1000
fixed:
  base_mode: free_flying
  target_com: [0.75, 0.0, 0.5]
  target_attitude_deg: [-60.0, 140.0, 180.0]   # ZYX Euler (MATLAB eul2rotm default)
  target_velocity: [0.0, 0.0, 0.0]
  target_omega_deg: [0.0, 0.0, 0.0]
  grasp_point: [0.84, 0.17, 0.81]
  body: {name: body, size: [0.5, 0.5, 0.46], center: [0.0, 0.0, -0.05]}     # target frame
  array: {name: array, size: [0.02, 1.0, 0.4], center: [0.0, -0.75, 0.0]}
randomisation: {}
