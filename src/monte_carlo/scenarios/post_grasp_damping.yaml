# Sensitivity of paper 001 case 4 to the ball joint's damping, which the paper does not give:
# D log-uniform-ish over [2, 50] N m s/rad (uniform here; the report plots success against it),
# everything else as case 4.
system: post_grasp
description: paper 001 case 4 with the ball-joint damping in U[2, 50] N m s/rad
guidance: classical
seed: 1005
runs: 100
fixed:
  duration: 420.0
  payload_kind: spherical
  stiffness: 20.0
randomisation:
  mass: [10.0, 200.0]
  residual_spin_deg: 5.0
distributions:
  damping: {dist: uniform, low: 2.0, high: 50.0}
