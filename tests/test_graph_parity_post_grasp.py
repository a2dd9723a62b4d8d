"""Paper 001's post-grasp episode as the ROS graph equals the in-process one (lockstep).

Real node processes on a private ROS_DOMAIN_ID: plant_sim carries the held target (welded, or on
its ball joint), target_sim publishes the goal, the monitor judges with the post_grasp task.
The error series must agree to 1e-9 and the verdicts must be equal.
"""

from dataclasses import replace

import numpy as np
import pytest
from drl_guidance.core.selection import build_guidance
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.post_grasp import TASK
from episodes import POST_GRASP_NEAR_GOAL, assert_same_episode


@pytest.mark.parametrize('scenario', [
    POST_GRASP_NEAR_GOAL,
    replace(POST_GRASP_NEAR_GOAL, payload_kind='spherical', residual_spin_deg=(0.5, -0.5, 0.5)),
], ids=['rigid', 'spherical'])
def test_the_post_grasp_graph_equals_the_in_process_episode(scenario, tmp_path):
    setup = TASK.setup(scenario)
    reference = run_episode(setup, build_guidance(setup.guidance))
    assert reference.verdict.success, reference.verdict
    if scenario.payload_kind == 'spherical':
        assert np.max(reference.extra['joint_angle']) > 0.0
    outcome = EpisodeGraph(setup, tmp_path).run(timeout=240.0)
    assert_same_episode(outcome, reference, samples=120)
    for key, values in reference.extra.items():
        np.testing.assert_allclose(outcome.result[key], values, rtol=0, atol=1e-9)
