"""One episode as ``spacegnc episode`` and ``spacegnc launch`` run it: motion synchronisation
(paper 000), or post-grasp reconfiguration (paper 001: ``post_grasp``, or a file of its keys);
a capture episode (paper 003, in process only) is :mod:`.episode_capture`'s.

``episode``: in process, with the scenario's guidance or ``--guidance``, writing
``ee_errors.png`` and ``.csv``; ``launch``: the same scenario as the ROS graph of
:mod:`episode_loop.graph`. Both print
the scenario and the verdict against the scenario's own thresholds. The arguments are
:mod:`.episode_command`'s.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from drl_guidance.core.safety_filter import FilteredGuidance
from drl_guidance.core.selection import build_guidance
from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.core.pose_errors import Thresholds
from episode_loop.core.run import EpisodeResult, run_episode
from episode_loop.graph import EPISODE_NODES, EpisodeGraph, launch_options, write_episode_file
from episode_loop.tasks import post_grasp
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup, sample_scenario
from spacegnc_util.core.dataclass_io import from_dict, load_yaml, read_yaml, to_dict

from .campaign_command import assignment
from .capture_system import SYSTEM as CAPTURE
from .core.scenario_file import merge
from .episode_capture import capture_episode, is_capture_name
from .figures import plot_ee_errors
from .motion_sync_system import check_duration, guidance_setup

#: The scenario of either task ``spacegnc episode`` runs.
Scenario = MotionSyncScenario | post_grasp.PostGraspScenario


#: Keys of a post-grasp scenario that a motion-synchronisation one lacks.
POST_GRASP_ONLY = (set(post_grasp.PostGraspScenario.__dataclass_fields__)
                   - set(MotionSyncScenario.__dataclass_fields__))


def task_of(name: str) -> str:
    """``motion_sync``, ``post_grasp`` or ``capture``: a shipped name (``capture`` and the
    ``capture_*`` campaigns), or a file by what it holds (a capture campaign's ``system``, a key
    only post-grasp has), read once here."""
    if name in ('motion_sync', 'post_grasp'):
        return name
    if is_capture_name(name):
        return 'capture'
    data = read_yaml(name, 'scenario')
    if not isinstance(data, dict):
        return 'motion_sync'                 # its loader names what is wrong
    if data.get('system') == CAPTURE.name:
        return 'capture'
    return 'post_grasp' if set(data) & POST_GRASP_ONLY else 'motion_sync'


def post_grasp_scenario(args: argparse.Namespace) -> post_grasp.PostGraspScenario:
    """Paper 001's case 1 drawn from ``--seed``, or a post-grasp scenario file."""
    if args.omega_deg is not None:
        raise ValueError('omega_deg: a post-grasp episode has no target spin')
    if args.scenario == 'post_grasp':
        chosen = post_grasp.sample_scenario(np.random.default_rng(args.seed))
    else:
        chosen = from_dict(post_grasp.PostGraspScenario, read_yaml(args.scenario, 'scenario'),
                           Path(args.scenario).name)
    if args.duration is not None:
        chosen = replace(chosen, duration=args.duration)
    return with_sets(chosen, args)


def scenario(args: argparse.Namespace, task: str) -> Scenario:
    """The shipped randomised scenario of ``task`` drawn from ``--seed``, or a scenario file."""
    omega = args.omega_deg
    if args.seed < 0:
        raise ValueError(f'seed: must be an integer >= 0, got {args.seed}')
    if args.duration is not None:
        check_duration(args.duration)
    if task == 'post_grasp':
        return post_grasp_scenario(args)
    if args.scenario == 'motion_sync':
        drawn = sample_scenario(np.random.default_rng(args.seed))
        omega = 1.0 if omega is None else omega
    else:
        drawn = load_yaml(MotionSyncScenario, args.scenario, 'scenario')
    overrides = {'omega_trg_deg': omega, 'duration': args.duration}
    chosen = replace(drawn, **{k: v for k, v in overrides.items() if v is not None})
    return with_sets(chosen, args)


def with_sets(chosen: Scenario, args: argparse.Namespace) -> Scenario:
    """``--set`` NAME=VALUE over the scenario's fields (e.g. a joint failure, paper 002)."""
    if args.set:
        sets = dict(assignment(text) for text in args.set)
        chosen = from_dict(type(chosen), merge(to_dict(chosen), sets), 'scenario')
    check_duration(chosen.duration)
    return chosen


def guided_setup(chosen: Scenario, guidance: str) -> EpisodeSetup:
    """The scenario's setup with ``--guidance`` (a bad policy file, or one trained for another
    task, is a bad scenario)."""
    setup = setup_of(chosen)
    return replace(setup, guidance=guidance_setup(setup.guidance, guidance))


def failures(chosen: Scenario) -> str:
    """``', joint 5 locked at 120 s'`` for the scenario line ('' with no failure)."""
    return ''.join(f', joint {lock.joint} locked at {lock.time:g} s'
                   for lock in getattr(chosen, 'locks', ()))


def region(thresholds: Thresholds) -> str:
    """The success region as the verdict line names it, e.g. ``5 cm / 5 cm / 5 deg``."""
    position = f'{100 * thresholds.position:g} cm'
    return f'{position} / {position} / {thresholds.attitude_deg:g} deg'


def setup_of(chosen: Scenario) -> EpisodeSetup:
    """The episode's sections, by the scenario's task."""
    if isinstance(chosen, post_grasp.PostGraspScenario):
        return post_grasp.episode_setup(chosen)
    return episode_setup(chosen)


def _describe(args: argparse.Namespace, chosen, guidance: str) -> tuple[str, str]:
    """The episode's first line and its figure's title."""
    joints = np.round(chosen.joint_offsets_deg, 1).tolist()
    if isinstance(chosen, post_grasp.PostGraspScenario):
        return (f'post-grasp reconfiguration, {guidance} guidance, {args.scenario} seed '
                f'{args.seed}: {chosen.target.mass:.1f} kg {chosen.payload_kind} target, goal '
                f'offset {np.round(chosen.goal_offset, 3).tolist()} m, '
                f'{np.linalg.norm(chosen.goal_rotation_deg):.1f} deg, joints q_m0 + {joints} deg',
                f'seed {args.seed}, {chosen.target.mass:.0f} kg {chosen.payload_kind}')
    return (f'motion synchronisation, {guidance} guidance, {args.scenario} seed '
            f'{args.seed}: target spin {chosen.omega_trg_deg:+.2f} deg/s, base offset '
            f'{np.round(chosen.base_offset, 3).tolist()} m, joints q_m0 + {joints} deg, grasp '
            f'point {np.round(chosen.grasp_point, 3).tolist()} m{failures(chosen)}',
            f'seed {args.seed}, {chosen.omega_trg_deg:+.1f} deg/s')


def episode(args: argparse.Namespace) -> int:
    """Run the episode in process; exit 0 on success, 1 on failure."""
    task = task_of(args.scenario)
    if task == 'capture':
        return capture_episode(args)
    chosen = scenario(args, task)
    guidance = args.guidance or 'classical'
    line, title = _describe(args, chosen, guidance)
    print(line)
    setup = guided_setup(chosen, guidance)
    law = build_guidance(setup.guidance)
    start = time.perf_counter()
    result = run_episode(setup, law)
    wall = time.perf_counter() - start
    out = Path(args.out)
    figure = plot_ee_errors(result, out / 'ee_errors.png', chosen.thresholds.position,
                            chosen.thresholds.attitude_deg, title)
    _write_series(result, out / 'ee_errors.csv')
    verdict = result.verdict
    print(f'{result.t[-1]:.1f} s simulated in {wall:.2f} s wall '
          f'({result.t[-1] / wall:.0f}x real time); smallest GJM singular value '
          f'{result.min_singular_value:.3f}')
    print_clearance(result.min_clearance, result.closest_pair)
    if isinstance(law, FilteredGuidance):
        print(f'safety filter: {law.filter.stats}')
    if verdict.success:
        print(f'verdict: SUCCESS: inside {region(chosen.thresholds)} from '
              f'{verdict.first_entry:.1f} s, longest stay {verdict.longest_inside:.1f} s')
    else:
        print(f'verdict: FAILURE ({verdict.cause}): longest stay {verdict.longest_inside:.1f} s')
    print(f'figure: {figure}')
    return 0 if verdict.success else 1


def launch(args: argparse.Namespace) -> int:
    """Run the episode as the ROS graph (or only write its file); exit 0 on success, 1 on a
    failed verdict, 3 when a node died (named: :attr:`~episode_loop.graph.GraphResult.lost`)."""
    task = task_of(args.scenario)
    if task == 'capture':
        raise ValueError(f'scenario: {args.scenario}: the capture task (paper 003) runs in '
                         f'process only, it has no ROS graph yet (spacegnc episode '
                         f'{args.scenario}, spacegnc mc capture_...)')
    chosen = scenario(args, task)
    setup = guided_setup(chosen, args.guidance or 'classical')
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
        return outcome.exit_code
    result = outcome.result
    simulated = simulated_time(result)
    early = '' if simulated >= chosen.duration - 1.0 / chosen.monitor_rate_hz - 1e-6 else (
        f' (stopped before its {chosen.duration:.1f} s)')
    print(f'{simulated:.1f} s simulated{early} in {outcome.wall:.1f} s wall '
          f'({simulated / max(outcome.wall, 1e-9):.1f}x real time)')
    if result['success']:
        print(f'verdict: SUCCESS: inside {region(chosen.thresholds)} from '
              f'{result["first_entry"]:.1f} s, longest stay {result["longest_inside"]:.1f} s')
    else:
        print(f'verdict: FAILURE ({result["cause"]}): longest stay '
              f'{result["longest_inside"]:.1f} s')
    print_clearance(result.get('min_clearance', math.inf), result.get('closest_pair', ''))
    if result.get('failures'):
        print(f'joint failures the monitor saw (joint@s): {result["failures"]}')
    if outcome.lost:
        print(f'lost a node: {outcome.cause}; see the node logs in {out}')
    return outcome.exit_code


def print_clearance(distance: float, pair: str) -> None:
    """The arm's smallest clearance to the target and its base, where it was measured."""
    if math.isfinite(distance):
        print(f'smallest clearance {distance:.3f} m ({pair})'
              + (': CONTACT' if distance < 0.0 else ''))


def simulated_time(result: dict) -> float:
    """How far the graph's episode got, s: the monitor's last sample (0 without one)."""
    t = result.get('t') or []
    return float(t[-1]) if t else 0.0


def _write_series(result: EpisodeResult, path: Path) -> None:
    with path.open('w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(['t_s', 'along_m', 'across_m', 'attitude_rad'])
        writer.writerows(zip(result.t, result.along, result.across, result.attitude,
                             strict=True))
