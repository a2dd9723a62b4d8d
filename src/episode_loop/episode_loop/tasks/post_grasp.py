"""The post-grasp reconfiguration task (paper 001): the grasped target carried to a goal pose.

The target is already grasped and stabilised at the ee: welded to it (``rigid``) or hung on a
passive ball joint with a torsional spring-damper (``spherical``). The plant carries it; the
controller's model (and so guidance's) does not: paper 001 takes its mass and inertia as
unknown and neglected. Its inertia is the target_sim geometry's, which scales with its mass.

Frames (world = base frame at t = 0; the base holds its station at rest)::

    o   world            ee  end effector            t   target (centre of mass, target axes)
    p   payload frame: the ball joint's child frame, at the ee origin, equal to ee at rest

The grasp is at the face centre, with the target's axes along the ee's, so ``eeMt = (I, [h/2,
0, 0])`` (the centre of mass 0.25 m ahead of the ee along its x axis). The goal is a target
pose ``oMt*`` drawn by :func:`target_sim.core.post_grasp.sample_post_grasp_pose` (a ball of 50
cm diameter, a cone of 30 deg aperture) around a nominal one; guidance and the monitor see it
as the desired ee pose ``oMee* = oMt* tMee`` (target_sim publishes it: a target at rest at
``oMt*`` grasped at its face centre with no standoff).

The nominal goal (``goal_position``, ``None``: the choice made here) is the stack's pose at the
nominal arm joints ``q_m0`` of the paper: target centre of mass ~2.53 m ahead of the base. The
paper's "5 m from the platform" is out of the servicer's reach (the ee reaches at most ~4.5 m
along the base x axis, and only at a singular full stretch); see the package README.

Errors (:func:`errors`, :data:`TASK`'s): the papers' position errors of the ee split on the base x
axis, and the attitude of the **target** (the payload frame ``p``, whose attitude includes the
ball joint's deflection; for ``rigid`` it is the ee's); the ee attitude error and the ball-joint
angle are extra columns.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from ctc_controller.core.ctc import ControllerSetup, CtcConfig
from navigation.core.measurement import NavigationSetup, NavNoiseConfig
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from space_manipulator_dynamics.core.plant import PlantConfig, PlantSetup
from spacegnc_util.core.validation import (
    require,
    require_choice,
    require_non_negative,
)
from target_sim.core.dynamics import TargetConfig
from target_sim.core.geometry import TargetGeometry
from target_sim.core.post_grasp import (
    DEFAULT_CONE_APERTURE_DEG,
    DEFAULT_SPHERE_DIAMETER,
    sample_post_grasp_pose,
)
from target_sim.core.setup import TargetSetup

from ..core.episode_setup import EpisodeSetup, GuidanceSetup, MonitorSetup
from ..core.pose_errors import pose_errors
from .common import EpisodeTiming, FunctionTask, check_vector
from .motion_sync import Q_M0_DEG

#: The task's name (the monitor section's ``task``).
NAME = 'post_grasp'

#: Held-target models of paper 001 (``PayloadConfig.kind`` less ``none``).
PAYLOAD_KINDS = ('rigid', 'spherical')

#: Margin kept from the arm's full stretch (singular) when a goal is checked, m.
REACH_MARGIN = 0.3

#: Reflected rotor inertia of each arm joint, kg m^2, in the plant and in the controller's
#: model alike (the servicer knows its own drives): a ~1:200 harmonic drive on a ~1.25e-4 kg m^2
#: rotor. The project default (0.1) leaves the light wrist so far below a held target's inertia
#: (21 kg m^2 about x at 20 kg) that the Table 1 gains on a model without the target give a
#: wrist loop that oscillates out of the 5 deg region (see the episode_loop README).
JOINT_ARMATURE = 5.0


def _servicer() -> ServicerConfig:
    return ServicerConfig(joint_armature=JOINT_ARMATURE)


def _ctc() -> CtcConfig:
    return CtcConfig(model=_servicer())


class PostGraspErrors(NamedTuple):
    """The judged errors (the first four, as :class:`~episode_loop.core.pose_errors.PoseErrors`)
    and the extra columns of paper 001's spherical-joint case."""

    along: float          # |r~ . x_b|, m
    across: float         # m
    attitude: float       # target (payload frame) attitude error, rad
    position: float       # |r~|, m
    ee_attitude: float    # ee attitude error, rad
    joint_angle: float    # ball-joint deflection, rad (0 when rigid)


@dataclass(frozen=True)
class PostGraspScenario(EpisodeTiming):
    """Everything that defines one post-grasp episode; drawn by :func:`sample_scenario`.

    :param payload_kind: ``rigid`` (welded) or ``spherical`` (ball joint at the ee).
    :param target: the held target's geometry and mass (its inertia follows, scaled by mass).
    :param stiffness: ball-joint torsional stiffness, N m/rad (``spherical``; see the README).
    :param damping: ball-joint torsional damping, N m s/rad (``spherical``).
    :param residual_spin_deg: (3,) initial ball-joint relative rate, payload axes, deg/s
        (paper 001 section 4.2.3; ``spherical`` only).
    :param joint_offsets_deg: (7,) initial arm joints minus ``Q_M0_DEG``, deg.
    :param goal_position: (3,) nominal goal of the target's centre of mass, world, m
        (``None``: the stack's position at ``Q_M0_DEG``).
    :param goal_offset: (3,) drawn goal position minus the nominal one, world, m.
    :param goal_rotation_deg: (3,) drawn goal attitude relative to the nominal one, rotation
        vector in nominal target axes, deg.
    :param setpoint_leak: 1/s, the guidance's set-point anti-windup, around the classical law
        and a policy alike (``drl_guidance.core.setpoint_leak``; 0: off, and the plain law
        oscillates with a heavy target).
    :param duration: episode length, s (paper 001: 420).
    :param controller_rate_hz: control (and integration) rate, Hz.
    :param monitor_rate_hz: rate of the error series, Hz.
    :param guidance_period: guidance sample time, s (paper 001: 0.3).
    :param min_singular_value: stop when the GJM's smallest singular value drops below it.
    :param thresholds: the success region (5 cm / 5 cm / 5 deg held 30 s).
    :param servicer: the true servicer less its payload (which this scenario adds); its joint
        armature :data:`JOINT_ARMATURE`.
    :param ctc: controller gains (Table 1) and model; the model must carry no payload
        (paper 001), with the servicer's armature.
    :param navigation: measurement models (paper 001: perfect).
    :param nav_seed: seed of their noise.
    """

    payload_kind: str = 'rigid'
    target: TargetGeometry = field(default_factory=TargetGeometry)
    stiffness: float = 20.0
    damping: float = 10.0
    residual_spin_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    joint_offsets_deg: tuple[float, ...] = (0.0,) * 7
    goal_position: tuple[float, float, float] | None = None
    goal_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    goal_rotation_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    setpoint_leak: float = 0.5
    servicer: ServicerConfig = field(default_factory=_servicer)
    ctc: CtcConfig = field(default_factory=_ctc)
    navigation: NavNoiseConfig = field(default_factory=NavNoiseConfig)
    nav_seed: int = 0

    def __post_init__(self) -> None:
        require_choice('payload_kind', self.payload_kind, PAYLOAD_KINDS)
        require_non_negative('stiffness', self.stiffness)
        require_non_negative('damping', self.damping)
        check_vector('residual_spin_deg', self.residual_spin_deg, 3)
        require(self.payload_kind == 'spherical' or not any(self.residual_spin_deg),
                'residual_spin_deg', 'needs payload_kind spherical (a welded target cannot '
                'spin relative to the ee)')
        check_vector('joint_offsets_deg', self.joint_offsets_deg, len(Q_M0_DEG))
        if self.goal_position is not None:
            check_vector('goal_position', self.goal_position, 3)
        check_vector('goal_offset', self.goal_offset, 3)
        check_vector('goal_rotation_deg', self.goal_rotation_deg, 3)
        require_non_negative('setpoint_leak', self.setpoint_leak)
        require(self.servicer.payload.kind == 'none', 'servicer.payload.kind',
                'the scenario adds the held target itself (payload_kind, target)')
        require(self.ctc.model.payload.kind == 'none', 'ctc.model.payload.kind',
                'paper 001: the controller does not know the held target (must be none)')
        self.check_timing()

    @property
    def payload(self) -> PayloadConfig:
        """The held target as the plant carries it: centre of mass h/2 ahead of the ee."""
        geometry = self.target
        return PayloadConfig(kind=self.payload_kind, mass=geometry.mass,
                             inertia=tuple(np.diag(geometry.inertia).tolist()),
                             com=(-geometry.face_offset, 0.0, 0.0),
                             stiffness=self.stiffness, damping=self.damping)

    @property
    def true_servicer(self) -> ServicerConfig:
        """The plant's servicer: the scenario's one holding the target."""
        return replace(self.servicer, payload=self.payload)


@dataclass(frozen=True)
class Randomisation:
    """Per-episode ranges of paper 001 (uniform); the cases are the file's choices.

    :param joint_offset_deg: each initial joint in q_m0 +- this, deg (paper: 15).
    :param sphere_diameter: goal position ball, m (paper: 0.5).
    :param cone_aperture_deg: goal attitude cone, full aperture, deg (paper: 30).
    :param mass: target mass range, kg (case 2: [10, 200]); ``None`` keeps the scenario's.
    :param residual_spin_deg: each ball-joint rate component in +- this, deg/s (case 4: 5).
    """

    joint_offset_deg: float = 15.0
    sphere_diameter: float = DEFAULT_SPHERE_DIAMETER
    cone_aperture_deg: float = DEFAULT_CONE_APERTURE_DEG
    mass: tuple[float, float] | None = None
    residual_spin_deg: float = 0.0

    def __post_init__(self) -> None:
        if self.mass is not None:
            check_vector('randomisation.mass', self.mass, 2)
            require(0.0 < self.mass[0] <= self.mass[1], 'randomisation.mass',
                    f'expected 0 < low <= high, kg, got {list(self.mass)}')


def sample_scenario(rng: np.random.Generator, randomisation: Randomisation | None = None,
                    base: PostGraspScenario | None = None) -> PostGraspScenario:
    """Draw one episode's conditions from ``rng`` around ``base`` (the paper's section 4)."""
    rnd = randomisation or Randomisation()
    base = base or PostGraspScenario()
    joints = rng.uniform(-rnd.joint_offset_deg, rnd.joint_offset_deg, len(Q_M0_DEG))
    nominal = nominal_goal(base)
    drawn = sample_post_grasp_pose(nominal, rng, rnd.sphere_diameter, rnd.cone_aperture_deg)
    target = base.target
    if rnd.mass is not None:
        target = replace(target, mass=float(rng.uniform(*rnd.mass)))
    spin = base.residual_spin_deg
    if rnd.residual_spin_deg > 0.0:
        spin = tuple(rng.uniform(-rnd.residual_spin_deg, rnd.residual_spin_deg, 3).tolist())
    return replace(
        base, joint_offsets_deg=tuple(joints.tolist()), target=target, residual_spin_deg=spin,
        goal_offset=tuple((drawn.translation - nominal.translation).tolist()),
        goal_rotation_deg=tuple(np.rad2deg(
            pin.log3(nominal.rotation.T @ drawn.rotation)).tolist()))


@cache
def _stack_at_q_m0(servicer: ServicerConfig, target: TargetGeometry) -> pin.SE3:
    """``oMt`` of the held target with the base at the origin and the arm at ``Q_M0_DEG``."""
    model = ServicerModel(servicer)
    ee = model.ee_placement(model.configuration(joints=np.deg2rad(Q_M0_DEG)))
    return ee * pin.SE3(np.eye(3), np.array((-target.face_offset, 0.0, 0.0)))


@cache
def _reach(servicer: ServicerConfig) -> tuple[NDArray[np.float64], float]:
    """The shoulder (second arm joint) position at rest and the arm's reach from it, m: the
    sum of the distances between successive joint origins and the ee (the full stretch)."""
    model = ServicerModel(servicer)
    q = model.configuration()
    model.ee_placement(q)                     # forward kinematics into model.data
    origins = [model.data.oMi[j].translation.copy() for j in range(3, model.model.njoints)]
    points = origins + [model.ee_placement(q).translation]
    lengths = [np.linalg.norm(b - a) for a, b in zip(points[:-1], points[1:], strict=True)]
    return origins[0], float(sum(lengths))


def nominal_goal(scenario: PostGraspScenario) -> pin.SE3:
    """The nominal goal ``oMn`` of the target: ``goal_position`` with the attitude the target
    has at ``Q_M0_DEG`` (the stack's pose there when ``goal_position`` is ``None``)."""
    stack = _stack_at_q_m0(scenario.servicer, scenario.target)
    if scenario.goal_position is None:
        return stack
    return pin.SE3(stack.rotation, np.array(scenario.goal_position, dtype=float))


def goal_pose(scenario: PostGraspScenario) -> pin.SE3:
    """The drawn goal ``oMt*`` of the target, world."""
    nominal = nominal_goal(scenario)
    rotation = nominal.rotation @ pin.exp3(np.deg2rad(scenario.goal_rotation_deg))
    return pin.SE3(rotation, nominal.translation + np.array(scenario.goal_offset))


def check_reachable(scenario: PostGraspScenario) -> None:
    """A ValueError naming the goal's field (``goal_position``, else ``goal_offset``, the one a
    user sets) when the goal's ee pose is beyond the arm's reach less :data:`REACH_MARGIN` (the
    full stretch is singular)."""
    shoulder, reach = _reach(scenario.servicer)
    ee_goal = goal_pose(scenario).translation + goal_pose(scenario).rotation @ np.array(
        (scenario.target.face_offset, 0.0, 0.0))
    distance = float(np.linalg.norm(ee_goal - shoulder))
    field_name = 'goal_position' if scenario.goal_position is not None else 'goal_offset'
    require(distance <= reach - REACH_MARGIN, field_name,
            f"the goal puts the ee {distance:.2f} m from the shoulder, beyond the arm's reach "
            f"of {reach:.2f} m less {REACH_MARGIN} m (the singular full stretch); paper 001's "
            '5 m is out of reach of this servicer (see the episode_loop README)')


def episode_setup(scenario: PostGraspScenario) -> EpisodeSetup:
    """Resolve a scenario into the sections every block of the episode needs."""
    sc = scenario
    check_reachable(sc)
    servicer = sc.true_servicer
    model = ServicerModel(servicer)
    joints0 = np.deg2rad(np.asarray(Q_M0_DEG) + np.asarray(sc.joint_offsets_deg))
    q0 = model.configuration(joints=joints0)
    v0 = np.zeros(model.nv)
    if model.layout.payload_v is not None:
        v0[model.layout.payload_v] = np.deg2rad(sc.residual_spin_deg)
    arm_q0 = tuple(joints0.tolist())
    goal = goal_pose(sc)
    return EpisodeSetup(
        plant=PlantSetup(PlantConfig(servicer, sc.dt), tuple(q0.tolist()), tuple(v0.tolist()),
                         sc.duration),
        # The goal as target_sim publishes it: a target at rest at oMt*, grasped at its face
        # centre with no standoff, so its grasp frame is the desired ee pose.
        target=TargetSetup(
            TargetConfig(geometry=sc.target, position=tuple(goal.translation.tolist()),
                         quaternion=tuple(pin.Quaternion(goal.rotation).coeffs().tolist())),
            grasp_point=(sc.target.face_offset, 0.0, 0.0), standoff=0.0,
            period=sc.monitor_dt),
        navigation=NavigationSetup(
            replace(sc.navigation, servicer_period=sc.dt, target_period=sc.monitor_dt),
            sc.nav_seed),
        controller=ControllerSetup(sc.ctc, arm_q0=arm_q0, rate_hz=sc.controller_rate_hz,
                                   setpoint_period=sc.guidance_period),
        guidance=GuidanceSetup(period=sc.guidance_period, model=sc.ctc.model,
                               nominal_joints=tuple(np.deg2rad(Q_M0_DEG).tolist()),
                               arm_q0=arm_q0, setpoint_leak=sc.setpoint_leak, task=NAME),
        monitor=MonitorSetup(NAME, sc.thresholds, sc.duration, sc.monitor_dt,
                             sc.guidance_period, sc.min_singular_value, servicer),
    )


def post_grasp_errors(base_rotation: NDArray[np.float64], ee: pin.SE3, goal: pin.SE3,
                      payload_rotation: NDArray[np.float64] | None = None) -> PostGraspErrors:
    """The errors of the module docstring; ``payload_rotation`` is the ball joint's ``eeRp``
    (``None``: rigid, the target turns with the ee)."""
    ee_errors = pose_errors(base_rotation, ee, goal)
    if payload_rotation is None:
        return PostGraspErrors(*ee_errors, ee_errors.attitude, 0.0)
    target_rotation = ee.rotation @ payload_rotation
    attitude = float(np.linalg.norm(pin.log3(target_rotation.T @ goal.rotation)))
    joint_angle = float(np.linalg.norm(pin.log3(payload_rotation)))
    return PostGraspErrors(ee_errors.along, ee_errors.across, attitude, ee_errors.position,
                           ee_errors.attitude, joint_angle)


#: Paper 001's task on the episode loop (see :class:`~episode_loop.core.task.Task`).
TASK = FunctionTask(NAME, PostGraspScenario, Randomisation, sample_scenario, episode_setup,
                    post_grasp_errors)
