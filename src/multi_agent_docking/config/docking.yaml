# Parameters of the docking nodes (spacegnc launch docking sets them; for ros2 run by hand).
# Everything else (seed, task, comm, guidance) comes from the episode file's docking section.
/**:
  ros__parameters:
    episode_file: ''
docking_plant:
  ros__parameters:
    result_file: ''
    min_publishers: 3
docking_guidance:
  ros__parameters:
    agent: 0
