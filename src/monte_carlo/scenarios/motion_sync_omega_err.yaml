# Paper 000, robustness to a synchronisation error: the target spins omega_err in
# [-0.5, 0.5] deg/s faster or slower than the base, so the grasp point moves in the base frame.
system: motion_sync
description: paper 000 with omega_err in [-0.5, 0.5] deg/s
guidance: classical
seed: 0
runs: 40
fixed:
  duration: 420.0
randomisation:
  omega_err_deg: [-0.5, 0.5]
