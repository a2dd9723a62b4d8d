# nav_noise parameters. config_file: a NavNoiseConfig YAML (e.g. share/navigation/config/noise/
# paper004_table_x.yaml); empty: perfect navigation, every output equals its input.
/**:
  ros__parameters:
    config_file: ''
    seed: 0
    # episode YAML written by spacegnc launch: its navigation section sets the models and the seed
    # (then config_file and seed are not used)
    episode_file: ''
    # a stamp more than this many sim seconds after the last accepted on its topic is rejected (the
    # plant and the target send every tick; at least one tick)
    horizon: 1.0
