"""Paper 001's nominal case closed by the classical baseline, which knows nothing of the target."""

from dataclasses import replace

import numpy as np
from drl_guidance.core.selection import build_guidance
from drl_guidance.core.setpoint_leak import SetpointLeak
from episode_loop.core.loop import EpisodeSim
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


def test_with_a_heavy_target_the_set_point_anti_windup_is_what_keeps_the_loop_stable():
    """160 kg at the ee: the controller, blind to it, has a fraction of its gain; the plain law
    winds its set-point up and oscillates out of the region, the anti-windup holds it."""
    scenario = TASK.sample(np.random.default_rng(1), Randomisation(mass=(10.0, 200.0)),
                           PostGraspScenario())
    assert scenario.target.mass > 150.0
    results = {}
    for leak in (0.0, scenario.setpoint_leak):
        setup = TASK.setup(replace(scenario, setpoint_leak=leak))
        results[leak] = run_episode(setup, build_guidance(setup.guidance)).verdict
    assert not results[0.0].success
    assert results[scenario.setpoint_leak].success, results


def test_the_anti_windup_replays_the_set_point_the_controller_really_has():
    """The leak acts on ``q_sp - q`` of the controller's own integration, replayed from arm_q0."""
    setup = TASK.setup(TASK.sample(np.random.default_rng(2), Randomisation(),
                                   PostGraspScenario()))
    sim = EpisodeSim(setup)
    leak = SetpointLeak.of(setup.guidance)
    law = build_guidance(replace(setup.guidance, setpoint_leak=0.0))
    for _ in range(20):
        nav = sim.nav_state()
        np.testing.assert_array_equal(leak.correct(np.zeros(7), nav.joints),
                                      -leak.gain * (sim.setpoint()[0] - nav.joints))
        sim.step(leak.apply(law(nav), nav.joints, 0.06))
