# plant_sim parameters (spacegnc launch passes episode_file; the episode itself comes from it).
/**:
  ros__parameters:
    episode_file: ''
    mode: lockstep
    start_delay: 0.5
    clock_period: 0.1
    marker_period: 0.1
