# recorder: every topic (or the listed ones) to a rosbag2 directory with MCAP storage.
# output (the bag directory, required) is given at start: -p output:=DIR
/**:
  ros__parameters:
    topics: []                                # [] = every topic discovered; /clock always
    exclude: ['/rosout', '/parameter_events']
    chunk_size: 1048576                       # bytes per chunk: the most a crash can lose
    compression: zstd                         # zstd, lz4 or none
    # bag directory to create (required; must not exist or be empty)
    output: ''
