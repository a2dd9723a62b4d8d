# Paper 001 case 1, nominal post-grasp reconfiguration: a 20 kg target welded to the ee (its
# inertia from the target_sim geometry), the arm joints within +-15 deg of q_m0, the target's
# goal uniform in a 50 cm ball and a 30 deg cone about the stack's pose at q_m0 (the paper's 5 m
# is out of reach: see the episode_loop README); 420 s, success = 5 cm / 5 cm / 5 deg for 30 s.
system: post_grasp
description: paper 001 case 1, nominal (20 kg rigid)
guidance: classical
seed: 1001
runs: 200
fixed:
  duration: 420.0
  payload_kind: rigid
randomisation: {}     # paper 001's draw (episode_loop.tasks.post_grasp Randomisation defaults)
