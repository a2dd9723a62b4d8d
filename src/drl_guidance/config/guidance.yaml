# guidance parameters (the guidance law and its settings come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    # a policy file to act with instead of the episode file's guidance ('ppo': the shipped one)
    policy_file: ''
