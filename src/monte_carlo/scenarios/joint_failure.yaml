# Paper 002, joint-failure management: one arm joint locked at its initial angle from t = 0,
# paper 000's initial conditions otherwise; 200 episodes per joint in the paper. One campaign
# per joint: joint 1 here, the others with --set, e.g.
#   spacegnc mc joint_failure --set 'locks=[{joint: 3}]' --out results/mc/joint_failure_3
system: motion_sync
description: "paper 002, one locked joint (joint 1 here; --set 'locks=[{joint: N}]' for joint N)"
guidance: classical
seed: 0
runs: 200
fixed:
  duration: 420.0
  locks:
    - {joint: 1, time: 0.0}
randomisation: {}
