"""Paper 001's nominal case closed by the classical baseline, which knows nothing of the target."""

from dataclasses import replace

import numpy as np
from drl_guidance.core.selection import build_guidance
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
    for leak in (0.0, scenario.dls_setpoint_leak):
        setup = TASK.setup(replace(scenario, dls_setpoint_leak=leak))
        results[leak] = run_episode(setup, build_guidance(setup.guidance)).verdict
    assert not results[0.0].success
    assert results[scenario.dls_setpoint_leak].success, results


def test_synced_to_the_controllers_set_point_the_baseline_labels_what_it_would_command():
    """DAgger labels: whoever flew the episode so far, the expert's anti-windup acts on the
    set-point the controller really has."""
    setup = TASK.setup(TASK.sample(np.random.default_rng(2), Randomisation(),
                                   PostGraspScenario()))
    flying, labeller = build_guidance(setup.guidance), build_guidance(setup.guidance)
    sim = EpisodeSim(setup)
    for k in range(20):
        rates = flying(sim.nav_state())
        if k % 2:                             # the labeller sees only every other step
            labeller.sync(*sim.setpoint())
            np.testing.assert_allclose(labeller(sim.nav_state()), rates, rtol=0, atol=1e-12)
        sim.step(rates)
