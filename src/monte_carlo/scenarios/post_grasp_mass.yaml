# Paper 001 case 2 (section 4.2.1): case 1 with the target mass in U[10, 200] kg (its inertia
# scales with it), still welded to the ee.
system: post_grasp
description: paper 001 case 2, mass U[10, 200] kg (rigid)
guidance: classical
seed: 1002
runs: 200
fixed:
  duration: 420.0
  payload_kind: rigid
randomisation:
  mass: [10.0, 200.0]
