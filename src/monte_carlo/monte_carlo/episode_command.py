"""``spacegnc episode`` and ``spacegnc launch``: the argparse side of one episode.

The work is in :mod:`.episode` (the dynamics, the guidance, matplotlib), imported when a
handler runs. A ``launch`` scenario named in the entry-point group ``spacegnc.launchers`` is
another package's graph (``docking``: multi_agent_docking's) and runs that package's
``launch(args)``, so this package imports none of them.
"""

from __future__ import annotations

import argparse
from importlib.metadata import entry_points

#: Entry-point group of the graphs ``spacegnc launch NAME`` runs: ``name = module:launch``.
LAUNCHERS = 'spacegnc.launchers'


def _episode(args: argparse.Namespace) -> int:
    from .episode import episode

    return episode(args)


def _launch(args: argparse.Namespace) -> int:
    launchers = entry_points(group=LAUNCHERS)
    if args.scenario in launchers.names:
        return launchers[args.scenario].load()(args)
    from .episode import launch

    return launch(args)


def _scenario_arguments(parser: argparse.ArgumentParser, out: str, out_help: str) -> None:
    parser.add_argument('scenario', nargs='?', default='motion_sync',
                        help='motion_sync (randomised, paper 000), post_grasp (paper 001, '
                        'case 1), a scenario YAML file of either, (episode only) capture or a '
                        'capture_* campaign (paper 003, its first run), or (launch only) '
                        'docking (paper 004, episode of --seed S)')
    parser.add_argument('--seed', type=int, default=0,
                        help='seed of the randomised initial conditions (motion_sync, '
                        'post_grasp)')
    parser.add_argument('--omega-deg', type=float,
                        help="target spin about its major axis, deg/s (default: 1 for "
                        "motion_sync, the file's for a scenario file)")
    parser.add_argument('--duration', type=float, help='episode length, s (default 420)')
    parser.add_argument('--set', action='append', default=[], metavar='NAME=VALUE',
                        help="fix a scenario field (dotted, YAML value), e.g. a joint failure "
                        "--set 'locks=[{joint: 5, time: 120}]'")
    parser.add_argument('--guidance',
                        help="classical, classical_aware (told the joints' health), ppo or a "
                        'policy file (default: classical); capture: resolved_rate or direct, '
                        "either with +filter (default: the campaign's)")
    parser.add_argument('--out', default=out, help=out_help)


def register_episode(commands: argparse._SubParsersAction) -> None:
    """Add ``episode`` to the ``spacegnc`` subcommands."""
    episode = commands.add_parser(
        'episode', help='one in-process episode (motion synchronisation, post-grasp or capture)')
    _scenario_arguments(episode, 'results/episode', 'folder for ee_errors.png and .csv')
    episode.set_defaults(handler=_episode)


def register_launch(commands: argparse._SubParsersAction) -> None:
    """Add ``launch`` to the ``spacegnc`` subcommands."""
    launch = commands.add_parser(
        'launch', help='one episode as the ROS graph: every node its own process')
    _scenario_arguments(launch, 'results/launch', 'folder for the episode file and node logs')
    launch.add_argument('--record', help='record every topic to this rosbag2 directory')
    launch.add_argument('--domain-id', type=int, metavar='0-232',
                        help='ROS_DOMAIN_ID (default: a free one: no live participant on its '
                        'ports, no other spacegnc graph on it)')
    launch.add_argument('--mode', choices=('lockstep', 'realtime'), default='lockstep',
                        help='lockstep: the plant steps when the efforts of the tick arrive; '
                        'realtime: on the wall clock, with a deadline on the controller')
    launch.add_argument('--rt-priority', type=int, default=0, metavar='N',
                        help='run the nodes under SCHED_FIFO: the control loop at N (11-99), '
                        'the others at N - 10 (needs root or CAP_SYS_NICE; default 0: off)')
    launch.add_argument('--foxglove', type=int, nargs='?', const=8765, metavar='PORT',
                        help='stream every topic live to the Foxglove app over its WebSocket '
                        'protocol on ws://127.0.0.1:PORT (default 8765)')
    launch.add_argument('--timeout', type=float, default=3600.0,
                        help='wall seconds before the episode is abandoned')
    launch.add_argument('--write-only', action='store_true',
                        help='only write OUT/episode.yaml (for ros2 launch or docker compose)')
    launch.set_defaults(handler=_launch)
