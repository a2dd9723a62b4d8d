"""Paper 003's capture task: geometry of the cases, reachability, bad input, eq. (12)."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from episode_loop.tasks import get_task
from episode_loop.tasks.capture import (
    A2,
    A3,
    D1,
    Q0,
    CaptureScenario,
    arm_ik,
    episode_setup,
    initial_configuration,
    paper_case,
    reachable,
    sample_scenario,
)
from episode_loop.tasks.capture_episode import C1, CaptureSim, run_capture
from space_manipulator_dynamics.core.collision import BoxObstacle
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.core.dataclass_io import from_dict

CASES = ('cooperative_flying', 'cooperative_floating', 'noncooperative_flying',
         'noncooperative_floating')


def test_the_task_is_registered():
    assert get_task('capture').scenario_type is CaptureScenario


@pytest.mark.parametrize('case', CASES)
def test_the_goal_starts_at_the_table_5_grasp_point(case):
    scenario = paper_case(case)
    sim = CaptureSim(scenario)
    np.testing.assert_allclose(sim.goal().translation, scenario.grasp_point, atol=1e-12)
    np.testing.assert_allclose(sim.target.pose.translation, scenario.target_com, atol=1e-12)


def test_the_arm_starts_vertical_with_the_ee_at_the_paper_height():
    scenario = paper_case('cooperative_flying')
    servicer = ServicerModel(scenario.servicer)
    ee = servicer.ee_placement(initial_configuration(scenario))
    np.testing.assert_allclose(ee.translation, [0.0, 0.0, D1 + A2 + A3], atol=1e-12)


def test_arm_ik_solutions_reach_the_point():
    servicer = ServicerModel(paper_case('cooperative_flying').servicer)
    rng = np.random.default_rng(2)
    for _ in range(20):
        point = rng.uniform(-0.8, 0.8, 3)
        solutions = arm_ik(point)
        assert len(solutions) == 4
        for joints in solutions:
            q = servicer.configuration((0.0, 0.0, -0.6), joints=joints)
            np.testing.assert_allclose(servicer.ee_placement(q).translation, point, atol=1e-9)
    assert arm_ik(np.array([0.0, 0.0, D1 + A2 + A3 + 0.01])) == []


def test_the_cooperative_case_is_reachable_and_the_drifting_one_only_late():
    assert reachable(paper_case('cooperative_flying'))
    drifting = paper_case('noncooperative_flying')
    assert np.linalg.norm(np.subtract(drifting.grasp_point, (0, 0, D1))) > A2 + A3 + 0.3
    assert reachable(drifting)
    # the grasp point enters the arm's reach only after ~6.7 s (reading notes 3.6)
    assert not reachable(replace(drifting, duration=6.0))


def test_draws_start_clear_and_stay_near_the_case():
    case = paper_case('noncooperative_floating')
    rng = np.random.default_rng(7)
    for _ in range(20):
        drawn = sample_scenario(rng, None, case)
        episode_setup(drawn)                                 # raises if it starts in contact
        assert np.all(np.abs(np.subtract(drawn.target_com, case.target_com)) <= 0.1)
        assert 0.05 <= drawn.target_velocity[1] <= 0.15
        assert drawn.base_mode == 'free_floating'


def test_a_grasp_point_on_the_hull_is_an_error():
    with pytest.raises(ValueError, match=r'grasp_point: 0.000 m from the target hull'):
        replace(paper_case('cooperative_flying'), grasp_point=(0.75, 0.0, 0.5))


def test_an_obstacle_on_the_arm_at_start_is_an_error():
    scenario = replace(paper_case('cooperative_flying'), target_com=(0.0, 0.0, 1.0),
                       grasp_point=(0.0, 0.0, 1.5), target_attitude_deg=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r'obstacles\.body: body is -'):
        episode_setup(scenario)


def test_a_degenerate_array_in_a_scenario_file_is_an_error():
    with pytest.raises(ValueError, match=r'scenario\.array: array\.size: a degenerate box'):
        from_dict(CaptureScenario, {'array': {'name': 'array', 'size': [0.02, 0.0, 0.4]}},
                  'scenario')


def test_a_bad_base_mode_is_an_error():
    with pytest.raises(ValueError, match=r'base_mode'):
        CaptureScenario(base_mode='held')


def test_eq_12_return_of_an_arm_that_does_not_move():
    scenario = paper_case('cooperative_flying')
    result = run_capture(scenario, lambda nav: np.zeros(3))
    assert not result.captured and not result.collided and result.steps == 200
    # one reward per 0.1 s step, on the distance at its end (10 samples a step)
    expected = C1 * result.ee_distance[9::10].sum()
    assert result.episode_return == pytest.approx(expected, rel=1e-12)
    assert result.min_distance == pytest.approx(0.1 + 0.1273 - 0.04, abs=1e-9)   # link2-base
    assert result.closest_pair == 'link2-base_link'


def test_a_collision_is_counted_and_penalised():
    # the body straight above the arm's reach; joint 2 swings link 3 into it
    scenario = replace(paper_case('cooperative_flying'), target_com=(0.9, 0.0, 0.4),
                       target_attitude_deg=(0.0, 0.0, 0.0), grasp_point=(0.9, 0.0, 0.75),
                       body=BoxObstacle('body', (0.4, 0.4, 0.4)),
                       array=BoxObstacle('array', (0.02, 0.4, 0.4), (0.0, -0.5, 0.0)))
    result = run_capture(scenario, lambda nav: np.array([0.0, -0.5 if nav.t < 2.5 else 0.0, 0.0]))
    assert result.collided and result.collision_samples > 0
    assert result.min_distance < 0.0 and result.closest_pair.endswith('body')
    assert result.episode_return < C1 * result.ee_distance[9::10].sum() - 100.0


def test_base_modes_reach_the_plant():
    flying, floating = (episode_setup(paper_case(c)) for c in CASES[:2])
    assert flying.plant.config.servicer.mode == 'free_flying'
    assert floating.plant.config.servicer.mode == 'free_floating'
    assert flying.controller.arm_q0 == Q0


def test_free_floating_moves_the_base_and_free_flying_holds_it():
    moved = {}
    for case in CASES[:2]:
        sim = CaptureSim(paper_case(case))
        for _ in range(10):
            sim.step(np.array([0.5, -0.5, 0.5]))
        rotation = pin.Quaternion(sim.plant.q[3:7]).toRotationMatrix()
        moved[case] = float(np.linalg.norm(pin.log3(rotation)))
    assert moved['cooperative_floating'] > 1e-3
    assert moved['cooperative_flying'] < 0.1 * moved['cooperative_floating']
