# ctc_controller parameters (gains, limits and model come from episode_file: one scenario file).
/**:
  ros__parameters:
    episode_file: ''
    # lockstep: wait for every input of a tick; realtime: serve the newest state with the newest
    # set-point
    mode: lockstep
    # set-points (and, in lockstep, states) stamped more than this many sim seconds after the tick
    # served next are rejected: nothing of the graph is that far ahead
    horizon: 1.0
