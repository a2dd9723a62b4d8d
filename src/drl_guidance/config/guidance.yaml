# guidance parameters (the guidance law and its settings come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    # a policy file to act with instead of the episode file's guidance ('ppo': the one shipped
    # for the episode's task)
    policy_file: ''
    # put the safety filter behind the guidance law (the episode file's choice when false)
    safety_filter: false
    # inputs stamped more than this many sim seconds after the next guidance tick, or after the
    # newest input taken, are rejected: nothing of the graph is that far ahead
    horizon: 1.0
