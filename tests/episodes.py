"""Episodes the system tests share: a short one that succeeds, and its in-process reference."""

from dataclasses import replace

import numpy as np
import pytest
from drl_guidance.core.classical import DlsGuidance
from episode_loop.core.pose_errors import Thresholds
from episode_loop.core.run import EpisodeResult, run_episode
from episode_loop.graph import GraphResult
from episode_loop.tasks.motion_sync import Q_M0_DEG, MotionSyncScenario, episode_setup

#: Close to the goal and a short hold, so that a short episode has a success to agree on.
NEAR_GOAL = MotionSyncScenario(omega_trg_deg=2.0, base_offset=(0.02, -0.01, 0.01),
                               joint_offsets_deg=(1.0, -1.5, 1.0, 2.0, -1.0, 1.5, -2.0),
                               grasp_point=(0.1, -0.05), duration=15.0,
                               thresholds=Thresholds(hold_time=4.0))


def near_goal(**changes: object) -> MotionSyncScenario:
    return replace(NEAR_GOAL, **changes)


def in_process(scenario: MotionSyncScenario) -> EpisodeResult:
    """The reference: the same episode run in process with the classical baseline."""
    return run_episode(episode_setup(scenario), DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG)))


def assert_same_episode(outcome: GraphResult, reference: EpisodeResult, samples: int) -> None:
    """The graph's episode is the in-process one: series to 1e-9, the same verdict."""
    result = outcome.result
    assert result is not None, (outcome.cause, {k: v[-2000:] for k, v in outcome.logs.items()})
    assert len(result['t']) == len(reference.t) == samples
    np.testing.assert_allclose(result['t'], reference.t, atol=1e-12)
    for key in ('along', 'across', 'attitude'):
        np.testing.assert_allclose(result[key], getattr(reference, key), rtol=0, atol=1e-9)
    verdict = reference.verdict
    assert result['success'] == verdict.success is True
    assert result['cause'] == verdict.cause
    assert result['first_entry'] == pytest.approx(verdict.first_entry, abs=1e-9)
    assert result['longest_inside'] == pytest.approx(verdict.longest_inside, abs=1e-9)
    assert result['min_singular_value'] == pytest.approx(reference.min_singular_value, abs=1e-9)
