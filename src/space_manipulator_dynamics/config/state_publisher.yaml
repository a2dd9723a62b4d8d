# state_publisher parameters (spacegnc launch passes episode_file: the plant section gives the
# servicer model and the control period).
/**:
  ros__parameters:
    episode_file: ''
    # sim seconds between two servicer transforms on /tf (0: every plant tick, 100 Hz)
    period: 0.0
    # a state stamped more than this many sim seconds after the last of its topic is rejected
    horizon: 1.0
    target_frame: target
    goal_frame: goal
