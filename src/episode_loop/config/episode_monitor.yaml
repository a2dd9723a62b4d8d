# episode_monitor parameters (thresholds and duration come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    result_file: ''
