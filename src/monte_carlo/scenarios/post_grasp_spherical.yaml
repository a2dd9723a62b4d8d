# Paper 001 case 3 (section 4.2.2): case 2 with the target on a ball joint at the ee, torsional
# spring K = 20 N m/rad and damper D = 10 N m s/rad (see the episode_loop README); success judges
# the target's attitude (the ee's and the joint angle are extra columns).
system: post_grasp
description: paper 001 case 3, mass U[10, 200] kg + spherical joint (K 20, D 10)
guidance: classical
seed: 1003
runs: 200
fixed:
  duration: 420.0
  payload_kind: spherical
  stiffness: 20.0
  damping: 10.0
randomisation:
  mass: [10.0, 200.0]
