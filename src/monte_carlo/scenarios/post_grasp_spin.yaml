# Paper 001 case 4 (section 4.2.3): case 3 with a residual spin of the target about the ball
# joint, each component of its initial relative rate in U[-5, 5] deg/s.
system: post_grasp
description: paper 001 case 4, case 3 + residual spin U[-5, 5] deg/s per component
guidance: classical
seed: 1004
runs: 200
fixed:
  duration: 420.0
  payload_kind: spherical
  stiffness: 20.0
  damping: 10.0
randomisation:
  mass: [10.0, 200.0]
  residual_spin_deg: 5.0
