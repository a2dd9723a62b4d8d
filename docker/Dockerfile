# spacegnc on the official ROS 2 Jazzy image (ros-base, Ubuntu 24.04), built the way the README
# builds it: tools/bootstrap makes .venv from requirements.lock and colcon-builds ros2_ws/.
# The venv carries its own ROS 2 wheels (rclpy, Fast DDS, common_interfaces), so the image's
# /opt/ros/jazzy is not sourced: our ENTRYPOINT replaces /ros_entrypoint.sh.
#
#   docker build -f docker/Dockerfile -t spacegnc .
#   docker run --rm spacegnc                      # one episode (spacegnc episode)
#   docker run --rm spacegnc episode --seed 3     # any other spacegnc command
FROM ros:jazzy-ros-base-noble

SHELL ["/bin/bash", "-o", "pipefail", "-c"]

# python3-venv: tools/bootstrap creates the venv with it (Ubuntu 24.04 has no python3.11, so the
# venv uses the system python3, 3.12; every pin in requirements.lock has a cp312 wheel).
# python3-dev, cmake, g++: bootstrap builds vendor/tf2_msgs (its Python extension) against the
# venv's ROS wheels, which have no tf2_msgs.
RUN apt-get update \
    && apt-get install -y --no-install-recommends python3-venv python3-dev cmake g++ \
    && rm -rf /var/lib/apt/lists/*

# An unprivileged user with a numeric id (10001: clear of the image's own ubuntu user, 1000).
RUN useradd --uid 10001 --user-group --create-home --shell /bin/bash spacegnc \
    && install -d -o spacegnc -g spacegnc /opt/spacegnc
USER 10001:10001
WORKDIR /opt/spacegnc

# torch==2.13.0 (the lock) must resolve to the CPU build 2.13.0+cpu, which PyTorch's CPU wheel
# index serves and pip prefers to PyPI's 2.13.0, the multi-GB CUDA build.
ENV PIP_EXTRA_INDEX_URL=https://download.pytorch.org/whl/cpu

# Dependencies first, in their own layer: a source change does not reinstall them.
COPY --chown=10001:10001 requirements.lock ./
COPY --chown=10001:10001 tools/bootstrap tools/
RUN PIP_NO_CACHE_DIR=1 tools/bootstrap --venv-only

# The workspace (.dockerignore keeps the host's .venv and ros2_ws build products out).
COPY --chown=10001:10001 . .
RUN PIP_NO_CACHE_DIR=1 tools/bootstrap

ENTRYPOINT ["/opt/spacegnc/.venv/bin/spacegnc"]
CMD ["episode"]
