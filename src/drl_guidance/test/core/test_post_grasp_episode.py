"""Paper 001's nominal case closed by the classical baseline, which knows nothing of the target."""

import numpy as np
from drl_guidance.core.selection import build_guidance
from episode_loop.core.run import run_episode
from episode_loop.tasks.post_grasp import TASK, PostGraspScenario, Randomisation


def test_the_baseline_carries_a_20_kg_welded_target_to_its_goal():
    scenario = TASK.sample(np.random.default_rng(0), Randomisation(), PostGraspScenario())
    setup = TASK.setup(scenario)
    assert setup.guidance.model.payload.kind == 'none'
    result = run_episode(setup, build_guidance(setup.guidance))
    assert result.verdict.success, result.verdict
    assert result.across[0] + result.along[0] > 0.1                  # it started far outside
    assert result.verdict.longest_inside > 300.0                      # and it stays there
    assert set(result.extra) == {'ee_attitude', 'joint_angle'}
    np.testing.assert_array_equal(result.extra['ee_attitude'], result.attitude)   # rigid
