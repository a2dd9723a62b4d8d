# Paper 003, Table 5 (non-cooperative target drifting 0.1 m/s, spinning (0.5, 1, 0) deg/s),
# free-flying base: the deterministic test case
# (one episode is the case: every run of it is the same episode). 200 steps of 0.1 s;
# capture = ee within 5 cm of the grasp point with no contact before it.
system: capture
description: paper 003, noncooperative, free-flying base
guidance: direct+filter
seed: 0
runs: 1
fixed:
  base_mode: free_flying
  target_com: [0.85, -1.0, 0.85]
  target_attitude_deg: [0.0, 0.0, 0.0]
  target_velocity: [0.0, 0.1, 0.0]
  target_omega_deg: [0.5, 1.0, 0.0]            # target frame
  grasp_point: [0.75, -1.0, 1.05]
  body: {name: body, size: [0.4, 0.5, 0.6], center: [0.22, 0.0, 0.0]}       # target frame
  array: {name: array, size: [0.4, 1.0, 0.02], center: [0.22, -0.75, 0.0]}
randomisation: null
