"""Episodes the system tests share: a short one that succeeds, and its in-process reference."""

from dataclasses import replace

import numpy as np
import pytest
from drl_guidance.core.classical import DlsGuidance
from episode_loop.core.pose_errors import Thresholds
from episode_loop.core.run import EpisodeResult, run_episode
from episode_loop.graph import GraphResult
from episode_loop.tasks.motion_sync import Q_M0_DEG, MotionSyncScenario, episode_setup
from episode_loop.tasks.post_grasp import PostGraspScenario
from target_sim.core.geometry import TargetGeometry

#: Close to the goal and a short hold, so that a short episode has a success to agree on.
NEAR_GOAL = MotionSyncScenario(omega_trg_deg=2.0, base_offset=(0.02, -0.01, 0.01),
                               joint_offsets_deg=(1.0, -1.5, 1.0, 2.0, -1.0, 1.5, -2.0),
                               grasp_point=(0.1, -0.05), duration=15.0,
                               thresholds=Thresholds(hold_time=4.0))


#: Paper 001's post-grasp episode near its goal, so that a 12 s episode has a success too.
POST_GRASP_NEAR_GOAL = PostGraspScenario(
    joint_offsets_deg=(0.5, -0.5, 0.5, 0.5, -0.5, 0.5, -0.5), goal_offset=(0.01, 0.0, -0.01),
    duration=12.0, target=TargetGeometry(mass=40.0), thresholds=Thresholds(hold_time=3.0))


def near_goal(**changes: object) -> MotionSyncScenario:
    return replace(NEAR_GOAL, **changes)


def in_process(scenario: MotionSyncScenario) -> EpisodeResult:
    """The reference: the same episode run in process with the classical baseline."""
    return run_episode(episode_setup(scenario), DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG)))


def differences(outcome: GraphResult, reference: EpisodeResult,
                samples: int | None = None) -> list[str]:
    """How the graph's episode differs from the in-process one: series to 1e-9, the same
    verdict and smallest clearance (``samples``: how many the series must have, the
    reference's by default)."""
    result = outcome.result
    if result is None:
        return [f'no verdict: {outcome.cause}; '
                + str({k: v[-2000:] for k, v in outcome.logs.items()})]
    samples = len(reference.t) if samples is None else samples
    if not len(result['t']) == len(reference.t) == samples:
        return [f'{len(result["t"])} samples in the graph, {len(reference.t)} in process, '
                f'{samples} wanted']
    out = []
    if np.abs(np.asarray(result['t']) - reference.t).max() > 1e-12:
        out.append('the sample times differ')
    for key in ('along', 'across', 'attitude'):
        error = np.abs(np.asarray(result[key]) - getattr(reference, key)).max()
        if not error <= 1e-9:
            out.append(f'{key} differs by {error:.3g} (over 1e-9)')
    verdict = reference.verdict
    if not result['success'] == verdict.success is True:
        out.append(f'success: graph {result["success"]}, in process {verdict.success}')
    if result['cause'] != verdict.cause:
        out.append(f'cause: graph {result["cause"]!r}, in process {verdict.cause!r}')
    for key, value in (('first_entry', verdict.first_entry),
                       ('longest_inside', verdict.longest_inside),
                       ('min_singular_value', reference.min_singular_value)):
        if result[key] != pytest.approx(value, abs=1e-9):
            out.append(f'{key}: graph {result[key]}, in process {value}')
    if np.isfinite(reference.min_clearance):
        graph = (result.get('min_clearance'), result.get('closest_pair'))
        if graph != (pytest.approx(reference.min_clearance, abs=1e-9), reference.closest_pair):
            out.append(f'clearance: graph {graph}, in process '
                       f'{(reference.min_clearance, reference.closest_pair)}')
    return out


def assert_same_episode(outcome: GraphResult, reference: EpisodeResult, samples: int) -> None:
    """The graph's episode is the in-process one: series to 1e-9, the same verdict."""
    assert outcome.result is not None, (outcome.cause,
                                        {k: v[-2000:] for k, v in outcome.logs.items()})
    problems = differences(outcome, reference, samples)
    assert not problems, problems
