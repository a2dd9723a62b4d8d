# episode_monitor parameters (thresholds and duration come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    result_file: ''
    # nodes whose disappearance from the graph ends the episode as a failure (one that never came,
    # the recorder of a run that records nothing, is never lost)
    watch_nodes: [plant_sim, target_sim, nav_noise, guidance, ctc_controller, state_publisher, recorder]
    # subscribe to the states (tick 0 waits for that) only once the liveliness of every watched node
    # is held, so that a node dead after tick 0 is always named (the launcher sets it, with the
    # nodes of its graph)
    wait_for_watched: false
