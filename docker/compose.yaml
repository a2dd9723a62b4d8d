# Generated from the node table (episode_loop/graph_nodes.py): do not edit, run
#   python -m episode_loop.compose > docker/compose.yaml
#
# One service per node of a motion-synchronisation episode, each its own container from the
# image of docker/Dockerfile, on one DDS domain; the episode file is written once by the
# `episode` service into a shared volume (one scenario file for every node).
#
#   docker compose -f docker/compose.yaml up --abort-on-container-exit
#
# Discovery crosses containers on the compose network (ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET);
# the monitor writes its verdict to the volume (/episode/result.json).
x-node: &node
  image: spacegnc:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  environment:
    ROS_DOMAIN_ID: "42"
    ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET
  volumes:
    - episode:/episode
  depends_on:
    episode:
      condition: service_completed_successfully

services:
  episode:
    image: spacegnc:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["launch", "motion_sync", "--seed", "0", "--write-only", "--out", "/episode"]
    volumes:
      - episode:/episode
  episode_monitor:
    <<: *node
    command: ["run", "episode_loop", "episode_monitor", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml",
              "-p", "result_file:=/episode/result.json", "-p", "use_sim_time:=true"]
  ctc_controller:
    <<: *node
    command: ["run", "ctc_controller", "ctc_controller", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "use_sim_time:=true",
              "-p", "mode:=lockstep"]
  guidance:
    <<: *node
    command: ["run", "drl_guidance", "guidance", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "use_sim_time:=true"]
  nav_noise:
    <<: *node
    command: ["run", "navigation", "nav_noise", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "use_sim_time:=true"]
  target_sim:
    <<: *node
    command: ["run", "target_sim", "target_sim", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "use_sim_time:=true"]
  state_publisher:
    <<: *node
    command: ["run", "space_manipulator_dynamics", "state_publisher", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "use_sim_time:=true"]
  plant_sim:
    <<: *node
    command: ["run", "space_manipulator_dynamics", "plant_sim", "--ros-args",
              "-p", "episode_file:=/episode/episode.yaml", "-p", "mode:=lockstep",
              "-p", "min_subscribers:=3", "-p", "max_lead:=0.5", "-p", "start_delay:=3.0"]

volumes:
  episode:
