"""``docker/compose.yaml``, written from the node table (:mod:`episode_loop.graph_nodes`).

One service per node of the episode, with the parameters ``spacegnc launch`` gives it, each
its own container. The file is generated and committed; after a change to the table:

    python -m episode_loop.compose > docker/compose.yaml

(``test/graph/test_node_table.py`` fails while the committed file differs.)
"""

from __future__ import annotations

import json

from episode_loop.graph_nodes import EPISODE_GRAPH, NodeSpec, run_arguments

#: Where the ``episode`` service writes the episode file, in the shared volume.
VOLUME = '/episode'
#: The run: no recorder in containers, lockstep.
ARGUMENTS = run_arguments(f'{VOLUME}/episode.yaml', f'{VOLUME}/result.json')
#: Parameters only the containers need: discovery across containers takes longer than on one
#: host, so the plant waits longer before tick 0.
COMPOSE_PARAMS = {'plant_sim': ('start_delay:=3.0',)}

HEADER = f"""\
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
# the monitor writes its verdict to the volume ({ARGUMENTS["result_file"]}).
x-node: &node
  image: spacegnc:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  environment:
    ROS_DOMAIN_ID: "42"
    ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET
  volumes:
    - episode:{VOLUME}
  depends_on:
    episode:
      condition: service_completed_successfully

services:
  episode:
    image: spacegnc:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["launch", "motion_sync", "--seed", "0", "--write-only", "--out", "{VOLUME}"]
    volumes:
      - episode:{VOLUME}
"""
FOOTER = """
volumes:
  episode:
"""


def command(node: NodeSpec) -> list[str]:
    """The container's command: ``spacegnc run`` of the node with its ``--ros-args``."""
    args = node.ros_args(ARGUMENTS)
    for assignment in COMPOSE_PARAMS.get(node.node_name, ()):
        args += ['-p', assignment]
    return ['run', node.package, node.executable, '--ros-args', *args]


def _flow(items: list[str], indent: int) -> str:
    """``items`` as a YAML flow sequence, ``-p``/``-r`` pairs kept on one line, wrapped."""
    words = [json.dumps(item) for item in items]
    groups, i = [], 0
    while i < len(words):
        pair = items[i] in ('-p', '-r') and i + 1 < len(words)
        groups.append(f'{words[i]}, {words[i + 1]}' if pair else words[i])
        i += 2 if pair else 1
    lines, line = [], ''
    for group in groups:
        if line and len(line) + len(group) + 2 > 99 - indent:
            lines.append(line + ',')
            line = group
        else:
            line = f'{line}, {group}' if line else group
    lines.append(line)
    return '[' + ('\n' + ' ' * indent).join(lines) + ']'


def compose_yaml() -> str:
    """The text of ``docker/compose.yaml``."""
    services = []
    for node in EPISODE_GRAPH:
        if node.runs(ARGUMENTS):
            prefix = '    command: '
            services.append(f'  {node.node_name}:\n    <<: *node\n'
                            f'{prefix}{_flow(command(node), len(prefix) + 1)}\n')
    return HEADER + ''.join(services) + FOOTER


def main() -> None:
    print(compose_yaml(), end='')


if __name__ == '__main__':
    main()
