"""The ``spacegnc`` command: episodes in process or as a ROS graph, campaigns, the node runner.

Exit codes: 0 success, 1 failed episode, 2 bad input (the message names the field).
"""

from __future__ import annotations

import argparse
import csv
import importlib
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml
from drl_guidance.core.classical import DlsGuidance
from episode_bags.commands import bag_info, bag_play
from episode_loop.core.run import EpisodeResult, run_episode
from episode_loop.graph import (
    EPISODE_NODES,
    EpisodeGraph,
    executable,
    launch_options,
    write_episode_file,
)
from episode_loop.tasks.motion_sync import (
    Q_M0_DEG,
    MotionSyncScenario,
    episode_setup,
    sample_scenario,
)
from spacegnc_util.core.dataclass_io import from_dict

from . import campaign_command
from .figures import plot_ee_errors

#: Modules with ``register(subparsers)`` adding one ``spacegnc train SYSTEM`` each.
TRAINERS = ('drl_guidance.training.command', 'multi_agent_docking.training')


def _scenario(args: argparse.Namespace) -> MotionSyncScenario:
    """The shipped randomised scenario drawn from ``--seed``, or a scenario file."""
    omega = args.omega_deg
    if args.scenario == 'motion_sync':
        scenario = sample_scenario(np.random.default_rng(args.seed))
        omega = 1.0 if omega is None else omega
    else:
        path = Path(args.scenario)
        try:
            data = yaml.safe_load(path.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise ValueError(f'scenario: cannot read {path}: {exc}') from None
        scenario = from_dict(MotionSyncScenario, data or {}, path.name)
    overrides = {'omega_trg_deg': omega, 'duration': args.duration}
    return replace(scenario, **{k: v for k, v in overrides.items() if v is not None})


def _episode(args: argparse.Namespace) -> int:
    scenario = _scenario(args)
    print(f'motion synchronisation, classical DLS guidance, {args.scenario} seed {args.seed}: '
          f'target spin {scenario.omega_trg_deg:+.2f} deg/s, base offset '
          f'{np.round(scenario.base_offset, 3).tolist()} m, joints q_m0 + '
          f'{np.round(scenario.joint_offsets_deg, 1).tolist()} deg, grasp point '
          f'{np.round(scenario.grasp_point, 3).tolist()} m')
    start = time.perf_counter()
    result = run_episode(episode_setup(scenario),
                         DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG)))
    wall = time.perf_counter() - start
    out = Path(args.out)
    figure = plot_ee_errors(result, out / 'ee_errors.png', scenario.thresholds.position,
                            scenario.thresholds.attitude_deg,
                            f'seed {args.seed}, {scenario.omega_trg_deg:+.1f} deg/s')
    _write_series(result, out / 'ee_errors.csv')
    verdict = result.verdict
    print(f'{result.t[-1]:.1f} s simulated in {wall:.2f} s wall '
          f'({result.t[-1] / wall:.0f}x real time); smallest GJM singular value '
          f'{result.min_singular_value:.3f}')
    if verdict.success:
        print(f'verdict: SUCCESS: inside 5 cm / 5 cm / 5 deg from {verdict.first_entry:.1f} s, '
              f'longest stay {verdict.longest_inside:.1f} s')
    else:
        print(f'verdict: FAILURE ({verdict.cause}): longest stay {verdict.longest_inside:.1f} s')
    print(f'figure: {figure}')
    return 0 if verdict.success else 1


def _launch(args: argparse.Namespace) -> int:
    if args.scenario == 'docking':      # paper 004's graph: multi_agent_docking owns it
        from multi_agent_docking.graph import launch
        return launch(args)
    scenario = _scenario(args)
    setup = episode_setup(scenario)
    out = Path(args.out)
    if args.write_only:
        print(f'episode file: {write_episode_file(setup, out)}')
        return 0
    graph = EpisodeGraph(setup, out, mode=args.mode, **launch_options(args))
    print(f'launching the episode graph on ROS_DOMAIN_ID {graph.domain_id} '
          f'({len(EPISODE_NODES)} nodes{", recording" if args.record else ""}), logs in {out}')
    outcome = graph.run(timeout=args.timeout)
    if outcome.result is None:
        print(f'verdict: FAILURE (no verdict: {outcome.cause}); see the node logs in {out}')
        return 1
    result = outcome.result
    print(f'{scenario.duration:.1f} s simulated in {outcome.wall:.1f} s wall '
          f'({scenario.duration / outcome.wall:.1f}x real time)')
    if result['success']:
        print(f'verdict: SUCCESS: inside from {result["first_entry"]:.1f} s, '
              f'longest stay {result["longest_inside"]:.1f} s')
        return 0
    print(f'verdict: FAILURE ({result["cause"]}): longest stay {result["longest_inside"]:.1f} s')
    return 1


def _run(args: argparse.Namespace) -> int:
    path = executable(args.package, args.executable)
    os.execv(path, [str(path), *args.arguments])


def _write_series(result: EpisodeResult, path: Path) -> None:
    with path.open('w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(['t_s', 'along_m', 'across_m', 'attitude_rad'])
        writer.writerows(zip(result.t, result.along, result.across, result.attitude,
                             strict=True))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='spacegnc', description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest='command', required=True)
    episode = commands.add_parser(
        'episode', help='one in-process motion-synchronisation episode (classical guidance)')
    _scenario_arguments(episode, 'results/episode', 'folder for ee_errors.png and .csv')
    episode.set_defaults(handler=_episode)
    launch = commands.add_parser(
        'launch', help='one episode as the ROS graph: every node its own process')
    _scenario_arguments(launch, 'results/launch', 'folder for the episode file and node logs')
    launch.add_argument('--record', help='record every topic to this rosbag2 directory')
    launch.add_argument('--domain-id', type=int, help='ROS_DOMAIN_ID (default: a fresh one)')
    launch.add_argument('--mode', choices=('lockstep', 'realtime'), default='lockstep',
                        help='lockstep: the plant steps when the efforts of the tick arrive; '
                        'realtime: on the wall clock, with a deadline on the controller')
    launch.add_argument('--rt-priority', type=int, default=0, metavar='N',
                        help='run the nodes under SCHED_FIFO: the control loop at N (11-99), '
                        'the others at N - 10 (needs root or CAP_SYS_NICE; default 0: off)')
    launch.add_argument('--timeout', type=float, default=3600.0,
                        help='wall seconds before the episode is abandoned')
    launch.add_argument('--write-only', action='store_true',
                        help='only write OUT/episode.yaml (for ros2 launch or docker compose)')
    launch.set_defaults(handler=_launch)
    train = commands.add_parser('train', help='train a policy (progress, checkpoints, resume)')
    trainers = train.add_subparsers(dest='system', required=True, metavar='SYSTEM')
    for module in TRAINERS:
        try:
            importlib.import_module(module).register(trainers)
        except ModuleNotFoundError as exc:   # a system whose package is not installed here
            if exc.name != module.split('.')[0]:
                raise
    run = commands.add_parser('run', help='run one node of the workspace, like ros2 run')
    run.add_argument('package')
    run.add_argument('executable')
    run.add_argument('arguments', nargs=argparse.REMAINDER, help='e.g. --ros-args -p x:=1')
    run.set_defaults(handler=_run)
    bag = commands.add_parser('bag', help='read or replay a recorded bag (rosbag2 + MCAP)')
    bag_commands = bag.add_subparsers(dest='bag_command', required=True)
    info = bag_commands.add_parser('info', help="a bag's topics, types, counts and duration")
    info.add_argument('bag', help='rosbag2 directory (or .mcap file)')
    info.set_defaults(handler=bag_info)
    play = bag_commands.add_parser('play', help='publish a bag back with its timing')
    play.add_argument('bag', help='rosbag2 directory (or .mcap file)')
    play.add_argument('--rate', type=float, default=1.0, help='speed factor, > 0 (default 1)')
    play.add_argument('--delay', type=float, default=0.5,
                      help='seconds for discovery before the first message (default 0.5)')
    play.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                      help='first wait until every topic has N subscribers (default 0)')
    play.add_argument('--no-clock', action='store_true',
                      help="publish no /clock (neither the bag's nor a synthesised one)")
    play.set_defaults(handler=bag_play)
    campaign_command.register(commands)
    return parser


def _scenario_arguments(parser: argparse.ArgumentParser, out: str, out_help: str) -> None:
    parser.add_argument('scenario', nargs='?', default='motion_sync',
                        help='motion_sync (randomised, paper 000), a scenario YAML file, or '
                        '(launch only) docking (paper 004, episode of --seed S)')
    parser.add_argument('--seed', type=int, default=0,
                        help='seed of the randomised initial conditions (motion_sync)')
    parser.add_argument('--omega-deg', type=float,
                        help="target spin about its major axis, deg/s (default: 1 for "
                        "motion_sync, the file's for a scenario file)")
    parser.add_argument('--duration', type=float, help='episode length, s (default 420)')
    parser.add_argument('--out', default=out, help=out_help)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except ValueError as exc:        # configuration errors name their field
        print(f'spacegnc: error: {exc}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
