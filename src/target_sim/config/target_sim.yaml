# target_sim parameters (the episode itself comes from episode_file, written by spacegnc launch).
/**:
  ros__parameters:
    episode_file: ''
    # a /clock more than this many sim seconds past the next step is rejected (the plant publishes
    # one every 10 s at the most)
    horizon: 10.0
