# episode_monitor parameters (thresholds and duration come from episode_file).
/**:
  ros__parameters:
    episode_file: ''
    result_file: ''
    # nodes whose disappearance from the graph ends the episode as a failure (one that never came,
    # the recorder of a run that records nothing, is never lost)
    watch_nodes: [plant_sim, target_sim, nav_noise, guidance, ctc_controller, state_publisher, recorder]
    # wall seconds without a message on a watched node's episode/alive topic, once one came, that
    # end the episode as lost_node:<name> (each node writes one a second)
    alive_timeout: 5.0
    # wall seconds without any input, after the first, that stand for a lost plant_sim never
    # heard from on its alive topic (1.5 times that: for any watched node on the graph never
    # heard from; keep it under the plant's effort_timeout / 1.5)
    silence_timeout: 5.0
