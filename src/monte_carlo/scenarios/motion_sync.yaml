# Paper 000, nominal motion synchronisation: the target spins at omega in [-3, 3] deg/s about its
# major axis, the base starts within +-25 cm of its station, the joints within +-15 deg of q_m0,
# the grasp point uniform on 60 % of the face; 420 s episodes, success = inside 5 cm / 5 cm /
# 5 deg continuously for 30 s.
system: motion_sync
description: paper 000 nominal (omega in [-3, 3] deg/s, base +-25 cm, joints +-15 deg)
guidance: classical
seed: 0
runs: 40
fixed:
  duration: 420.0
randomisation: {}     # paper 000's draw (drl_guidance Randomisation defaults)
