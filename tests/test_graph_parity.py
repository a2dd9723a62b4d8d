"""The ROS graph and the in-process runner give the same episode (lockstep, same scenario).

Real node processes on a private ROS_DOMAIN_ID: plant_sim, target_sim, nav_noise (perfect
navigation), guidance, ctc_controller, episode_monitor. The error series must agree to 1e-9 and
the verdicts must be equal.
"""

from dataclasses import replace

import numpy as np
import pytest
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from episodes import assert_same_episode, in_process, near_goal
from navigation.core.measurement import AttitudeNoise, ChannelNoise, NavNoiseConfig


@pytest.fixture
def scenario() -> MotionSyncScenario:
    return near_goal()


def test_graph_episode_equals_the_in_process_episode(scenario, tmp_path):
    reference = in_process(scenario)
    outcome = EpisodeGraph(episode_setup(scenario), tmp_path).run(timeout=240.0)
    assert_same_episode(outcome, reference, samples=150)


def test_a_bad_episode_file_stops_the_node_with_a_clear_error(scenario, tmp_path):
    setup = episode_setup(scenario)
    broken = replace(setup, plant=replace(setup.plant, q0=setup.plant.q0[:5]))
    outcome = EpisodeGraph(broken, tmp_path).run(timeout=60.0)
    assert outcome.result is None
    assert outcome.cause == 'node plant_sim exited with code 2'
    assert 'q: expected 14 values, got 5' in outcome.logs['plant_sim']


def test_with_noisy_navigation_the_graph_still_equals_the_in_process_episode(scenario, tmp_path):
    """Same measurement models and seed in nav_noise and in process: the same noisy episode."""
    noisy = replace(scenario, duration=6.0, nav_seed=7, navigation=NavNoiseConfig(
        joint_position=ChannelNoise(sigma=1e-4, quantization=1e-5),
        joint_velocity=ChannelNoise(sigma=1e-4),
        base_position=ChannelNoise(sigma=0.005, bias_sigma=0.001),
        base_attitude=AttitudeNoise(sigma=1e-3),
        target_position=ChannelNoise(sigma=0.02, delay=0.2, dropout=0.05),
        goal_position=ChannelNoise(sigma=0.01)))
    reference = in_process(noisy)
    perfect = in_process(replace(noisy, navigation=NavNoiseConfig()))
    assert np.abs(reference.across - perfect.across).max() > 1e-4    # the noise matters
    outcome = EpisodeGraph(episode_setup(noisy), tmp_path).run(timeout=240.0)
    assert outcome.result is not None, outcome.cause
    for key in ('along', 'across', 'attitude'):
        np.testing.assert_allclose(outcome.result[key], getattr(reference, key), rtol=0,
                                   atol=1e-9)
