# plant_sim parameters (spacegnc launch passes episode_file; the episode itself comes from it).
/**:
  ros__parameters:
    episode_file: ''
    mode: lockstep
    start_delay: 0.5
    clock_period: 0.1
    marker_period: 0.1
    # tick 0 waits until servicer/joint_states has this many subscribers (navigation, monitor,
    # recorder: nothing of the episode is missed)
    min_subscribers: 0
    # tick 0 waits until the node of this name subscribes to every topic that has a publisher (the
    # launcher names its recorder; "" = none)
    recorder: ''
    # lockstep: sim seconds the plant may run ahead of the last sample the monitor judged, so that
    # no listener falls behind the history (0: off)
    max_lead: 0.0
    # lockstep: wall seconds without the efforts of the current tick before the controller counts as
    # lost (armed by the first effort; above the seconds DDS takes to send a late-joining recorder
    # the history of a topic)
    effort_timeout: 10.0
    # realtime: ticks an effort is held before the controller counts as lost
    deadline_ticks: 3
    # JSON file for state-to-effort latencies, deadline misses and the safe hold (its tick, and the
    # last tick an effort came for), written at shutdown ("" = none)
    stats_file: ''
