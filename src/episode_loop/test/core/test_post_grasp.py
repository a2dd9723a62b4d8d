"""Paper 001's post-grasp task: its scenario's checks, its draw, its sections and its errors."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from ctc_controller.core.ctc import CtcConfig
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks import get_task
from episode_loop.tasks.post_grasp import (
    JOINT_ARMATURE,
    TASK,
    PostGraspScenario,
    Randomisation,
    goal_pose,
    nominal_goal,
    post_grasp_errors,
)
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from spacegnc_util.core.dataclass_io import from_dict
from target_sim.core.geometry import TargetGeometry


def test_the_task_is_found_by_name():
    assert get_task('post_grasp') is TASK


@pytest.mark.parametrize(('values', 'field'), [
    ({'target': {'mass': float('nan')}}, 'geometry.mass'),
    ({'target': {'mass': -5.0}}, 'geometry.mass'),
    ({'payload_kind': 'hinge'}, 'payload_kind'),
    ({'damping': -1.0}, 'damping'),
    ({'residual_spin_deg': [1.0, 0.0, 0.0]}, 'residual_spin_deg'),   # rigid cannot spin
    ({'joint_offsets_deg': [0.0] * 6}, 'joint_offsets_deg'),
    ({'duration': 420.1}, 'duration'),
    ({'ctc': {'model': {'payload': {'kind': 'rigid'}}}}, 'ctc.model.payload.kind'),
])
def test_a_bad_scenario_names_its_field(values, field):
    with pytest.raises(ValueError, match=rf'\b{field}: '):
        from_dict(PostGraspScenario, values, 'scenario')


def test_a_goal_out_of_reach_names_goal_position():
    """Paper 001's nominal 5 m is beyond this servicer's ~4.5 m full stretch."""
    with pytest.raises(ValueError, match=r'^goal_position: .*reach'):
        TASK.setup(PostGraspScenario(goal_position=(5.0, 0.0, 0.0)))
    TASK.setup(PostGraspScenario(goal_position=(3.0, 0.0, 0.0)))        # within reach


def test_the_draw_stays_in_the_papers_ranges_and_repeats_with_the_seed():
    rnd = Randomisation(mass=(10.0, 200.0), residual_spin_deg=5.0)
    base = PostGraspScenario(payload_kind='spherical')
    drawn = [TASK.sample(np.random.default_rng(seed), rnd, base) for seed in range(50)]
    assert TASK.sample(np.random.default_rng(3), rnd, base) == drawn[3]
    for sc in drawn:
        assert np.abs(sc.joint_offsets_deg).max() <= 15.0
        assert np.linalg.norm(sc.goal_offset) <= 0.25 + 1e-12           # 50 cm diameter ball
        goal_x = goal_pose(sc).rotation[:, 0]
        nominal_x = nominal_goal(sc).rotation[:, 0]
        assert np.degrees(np.arccos(np.clip(goal_x @ nominal_x, -1, 1))) <= 15.0 + 1e-9
        assert 10.0 <= sc.target.mass <= 200.0
        assert np.abs(sc.residual_spin_deg).max() <= 5.0
    assert len({sc.target.mass for sc in drawn}) == 50


def test_the_plant_carries_the_target_and_the_controller_and_guidance_do_not():
    sc = PostGraspScenario(payload_kind='spherical', target=TargetGeometry(mass=80.0),
                           residual_spin_deg=(1.0, -2.0, 3.0))
    setup = TASK.setup(sc)
    payload = setup.plant.config.servicer.payload
    assert payload.kind == 'spherical' and payload.mass == 80.0
    np.testing.assert_allclose(payload.inertia, np.diag(sc.target.inertia))    # scales with m
    assert payload.com == (0.25, 0.0, 0.0)                 # the CoM h/2 ahead of the ee
    for model in (setup.controller.config.model, setup.guidance.model):
        assert model.payload.kind == 'none'
        assert model.joint_armature == JOINT_ARMATURE
    assert setup.monitor.task == 'post_grasp'
    np.testing.assert_allclose(setup.plant.v0[-3:], np.deg2rad((1.0, -2.0, 3.0)))
    assert setup.plant.config.servicer.payload == replace(
        PayloadConfig(), kind='spherical', mass=80.0, inertia=payload.inertia,
        com=(0.25, 0.0, 0.0), stiffness=20.0, damping=10.0)


def test_the_goal_is_the_drawn_target_pose_seen_at_the_ee():
    """At q_m0 with nothing drawn, the ee sits on the goal: every error is zero."""
    sim = EpisodeSim(TASK.setup(PostGraspScenario()))
    errors = sim.errors()
    assert max(errors) < 1e-12
    sc = PostGraspScenario(goal_offset=(0.1, 0.0, 0.0), goal_rotation_deg=(0.0, 10.0, 0.0))
    goal = EpisodeSim(TASK.setup(sc)).goal()
    target_goal = goal * pin.SE3(np.eye(3), np.array((0.25, 0.0, 0.0)))
    np.testing.assert_allclose(target_goal.translation, goal_pose(sc).translation, atol=1e-12)
    np.testing.assert_allclose(target_goal.rotation, goal_pose(sc).rotation, atol=1e-12)


def test_on_the_ball_joint_the_targets_attitude_is_judged_and_the_ees_kept_apart():
    ee = pin.SE3(pin.exp3(np.array((0.0, 0.0, 0.02))), np.array((2.0, 0.1, 0.0)))
    goal = pin.SE3(np.eye(3), np.array((2.0, 0.0, 0.0)))
    deflection = pin.exp3(np.array((np.radians(6.0), 0.0, 0.0)))
    errors = post_grasp_errors(np.eye(3), ee, goal, deflection)
    assert errors.across == pytest.approx(0.1) and errors.along == pytest.approx(0.0)
    assert errors.ee_attitude == pytest.approx(0.02)
    assert errors.joint_angle == pytest.approx(np.radians(6.0))
    assert errors.attitude == pytest.approx(np.linalg.norm(pin.log3(ee.rotation @ deflection)))
    rigid = post_grasp_errors(np.eye(3), ee, goal)
    assert rigid.attitude == rigid.ee_attitude == pytest.approx(0.02)
    assert rigid.joint_angle == 0.0


def test_the_spherical_episode_records_the_extra_columns():
    sc = PostGraspScenario(payload_kind='spherical', residual_spin_deg=(0.0, 0.0, 5.0),
                           duration=3.0)
    sim = EpisodeSim(TASK.setup(sc))
    samples = sim.step(np.zeros(7))
    errors = samples[-1][1]
    assert errors.joint_angle > 0.0                          # the residual spin deflects it
    # the target's rotation is the ee's and then the joint's: a triangle of angles
    assert abs(errors.joint_angle - errors.ee_attitude) - 1e-12 <= errors.attitude
    assert errors.attitude <= errors.joint_angle + errors.ee_attitude + 1e-12


def test_servicer_must_come_without_payload():
    with pytest.raises(ValueError, match=r'^servicer.payload.kind: '):
        PostGraspScenario(servicer=ServicerConfig(payload=PayloadConfig(kind='rigid')))
    with pytest.raises(ValueError, match=r'^ctc.model.payload.kind: '):
        PostGraspScenario(ctc=CtcConfig(model=ServicerConfig(
            payload=PayloadConfig(kind='rigid'))))
