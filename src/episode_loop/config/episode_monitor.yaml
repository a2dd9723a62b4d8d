# episode_monitor parameters (thresholds and duration come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    result_file: ''
    # nodes whose disappearance from the graph ends the episode as a failure (one that never came,
    # the recorder of a run that records nothing, is never lost)
    watch_nodes: [plant_sim, target_sim, nav_noise, guidance, ctc_controller, state_publisher, recorder]
    # wall seconds without any input, after the first, that stand for a lost plant_sim when its
    # liveliness is not held (the liveliness lease)
    silence_timeout: 5.0
    # wall seconds the liveliness publisher of a watched node may be on the graph, its liveliness
    # never held, before the node counts as lost (DDS asserts a live one 3.3 s after it appears)
    liveliness_timeout: 8.0
