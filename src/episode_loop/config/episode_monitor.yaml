# episode_monitor parameters (thresholds and duration come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    result_file: ''
    # nodes whose disappearance from the graph ends the episode as a failure (one that never came,
    # the recorder of a run that records nothing, is never lost)
    watch_nodes: [plant_sim, target_sim, nav_noise, guidance, ctc_controller, state_publisher, recorder]
    # wall seconds without any input, after the first, that stand for a lost plant_sim when its
    # liveliness was never held (twice that: for any watched node on the graph whose liveliness
    # was never held)
    silence_timeout: 5.0
