# replay: a bag published back with its timing. bag (required) is given at start: -p bag:=DIR
/**:
  ros__parameters:
    rate: 1.0                 # recorded time / wall time
    publish_clock: true       # the bag's /clock, or one synthesised from the log times
    delay: 0.5                # s before the first message, for discovery
    wait_for_subscribers: 0   # wait for this many subscribers on every topic first
    # rosbag2 directory (or .mcap file) to play (required)
    bag: ''
