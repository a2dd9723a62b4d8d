# Issue 14's mid-episode failure (paper 002 locks at t = 0 only): one arm joint locked at its
# angle at a time uniform in [0, 210] s, unannounced to the controller; paper 000's initial
# conditions otherwise (the same draw per seed as joint_failure.yaml: the time comes from the
# run's distributions, not from the paper's draw). Joint 1 here, the others with --set, e.g.
#   spacegnc mc joint_failure_random_time --set 'locks=[{joint: 5}]'
system: motion_sync
description: "one locked joint at a time uniform in [0, 210] s (joint 1 here)"
guidance: classical
seed: 0
runs: 200
fixed:
  duration: 420.0
  locks:
    - {joint: 1, time: 0.0}
distributions:
  locks.0.time: {dist: uniform, low: 0.0, high: 210.0}
randomisation: {}
