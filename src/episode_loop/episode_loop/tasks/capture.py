"""The capture task (paper 003): paper 003's 3-DOF arm reaching a grasp point on a target without
touching the target, its own base or itself.

World frame = paper 003's observation frame: the arm's mount frame at t = 0 (Table 5's
coordinates), the base centre of mass 0.6 m below it (the base top face 0.1 m below the mount,
section 5). The target is a torque-free body (:mod:`target_sim`) whose collision proxy is two
boxes rigid with it (``body``, ``array``: an Aqua-like main body and its one solar array); the
grasp point is rigid with it too and is the goal (standoff 0). Capture: the ee within
``capture_radius`` of the grasp point (the episode ends there, as in the paper); the time
limit is 200 agent steps of 0.1 s (Table 3).

Choices (the paper is silent; see the package README): attitude as ZYX Euler angles (MATLAB's
``eul2rotm`` default), the body angular velocity in the target frame, joint rates limited to
``joint_rate_limit`` (0.5 rad/s, the URDF's), the proxy's boxes in the scenario file.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache

import numpy as np
import pinocchio as pin
from ctc_controller.core.ctc import ControllerSetup, CtcConfig
from navigation.core.measurement import NavigationSetup, NavNoiseConfig
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation
from space_manipulator_dynamics.core.collision import BoxObstacle, CollisionScene
from space_manipulator_dynamics.core.config import BASE_MODES, ServicerConfig, resolve_urdf
from space_manipulator_dynamics.core.model import ServicerModel, load_urdf_model
from space_manipulator_dynamics.core.plant import PlantConfig, PlantSetup
from spacegnc_util.core.validation import require, require_choice, require_positive
from target_sim.core.dynamics import TargetConfig
from target_sim.core.geometry import TargetGeometry
from target_sim.core.setup import TargetSetup

from ..core.episode_setup import EpisodeSetup, GuidanceSetup, MonitorSetup
from ..core.pose_errors import PoseErrors, Thresholds
from .common import EpisodeTiming, check_vector

#: Initial joints (Table 4), rad: the arm straight up.
Q0 = (0.0, float(np.pi / 2), 0.0)
#: The mount frame (world) in the base frame: 0.1 m above the 1 m deep base's top face.
MOUNT_HEIGHT = 0.6
#: DH (Table 1): shoulder height d1, upper arm a2, forearm a3, m.
D1, A2, A3 = 0.1273, 0.612, 0.5723
#: The arm's shapes' radius (paper 003: "cylinders with radii of 4 cm"), m.
LINK_RADIUS = 0.04


@dataclass(frozen=True)
class CaptureScenario(EpisodeTiming):
    """One capture episode (Table 5's rows, world = observation frame at t = 0).

    :param target_com: (3,) target centre of mass, m.
    :param target_attitude_deg: (3,) ZYX Euler angles of the target frame, deg.
    :param target_velocity: (3,) world velocity of the centre of mass, m/s.
    :param target_omega_deg: (3,) angular velocity in the target frame at t = 0, deg/s.
    :param grasp_point: (3,) grasp point at t = 0, world, m (rigid with the target).
    :param body: the main body's box, target frame.
    :param array: the solar array's box, target frame.
    :param target_inertia_proxy: the torque-free motion's mass model (a cylinder-and-panels
        :class:`TargetGeometry`; over 20 s at <= 1.5 deg/s its axes barely matter).
    :param joint_rate_limit: |rate| bound of every joint, rad/s (the action scale).
    :param capture_radius: capture when the ee is this close to the grasp point, m.
    :param base_mode: ``free_flying`` (the base held by the controller: paper 003's "base
        position remains fixed") or ``free_floating`` (unactuated, moving in reaction).
    """

    target_com: tuple[float, float, float] = (0.75, 0.0, 0.5)
    target_attitude_deg: tuple[float, float, float] = (-60.0, 140.0, 180.0)
    target_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    target_omega_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    grasp_point: tuple[float, float, float] = (0.84, 0.17, 0.81)
    body: BoxObstacle = BoxObstacle('body', (0.5, 0.5, 0.46), (0.0, 0.0, -0.05))
    array: BoxObstacle = BoxObstacle('array', (0.02, 1.0, 0.4), (0.0, -0.75, 0.0))
    target_inertia_proxy: TargetGeometry = field(default_factory=lambda: TargetGeometry(
        radius=0.3, height=0.4, mass=100.0, panel_span=1.0, panel_width=0.4))
    joint_rate_limit: float = 0.5
    capture_radius: float = 0.05
    duration: float = 20.0
    monitor_rate_hz: float = 100.0
    guidance_period: float = 0.1
    min_singular_value: float = 0.0
    base_mode: str = 'free_floating'

    def __post_init__(self) -> None:
        for name in ('target_com', 'target_attitude_deg', 'target_velocity',
                     'target_omega_deg', 'grasp_point'):
            check_vector(name, getattr(self, name), 3)
        require(self.body.name == 'body', 'body.name', f'must be body, got {self.body.name!r}')
        require(self.array.name == 'array', 'array.name',
                f'must be array, got {self.array.name!r}')
        require_positive('joint_rate_limit', self.joint_rate_limit)
        require_positive('capture_radius', self.capture_radius)
        require_choice('base_mode', self.base_mode, BASE_MODES)
        self.check_timing()
        # The ee can reach the grasp point only if the last link's capsule (its tip 4 cm past
        # the ee) then clears the body: the point must lie this far outside the hull.
        clearance = min(box_distance(self.grasp_in_target, box) for box in self.boxes)
        require(clearance >= self.capture_radius + LINK_RADIUS, 'grasp_point',
                f'{clearance:.3f} m from the target hull; a capture without contact needs >= '
                f'{self.capture_radius + LINK_RADIUS:.3f} m (capture radius + link radius)')

    @property
    def servicer(self) -> ServicerConfig:
        """The true servicer: paper 003's arm on its base, in ``base_mode``."""
        return ServicerConfig(urdf='servicer_3dof', mode=self.base_mode)

    @property
    def ctc(self) -> CtcConfig:
        """The joint-rate tracking controller (and the base hold when free flying); stiffer
        arm gains than paper 001's, as the 3-DOF arm is 24 kg: rates are tracked to mrad."""
        return CtcConfig(arm_kp=100.0, arm_kd=20.0, max_joint_torque=20.0,
                         max_base_force=500.0, max_base_torque=200.0, base_kp=4.0, base_kd=4.0,
                         model=self.servicer)

    @property
    def target_rotation(self) -> NDArray[np.float64]:
        """``R_wt`` at t = 0."""
        return Rotation.from_euler('ZYX', self.target_attitude_deg, degrees=True).as_matrix()

    @property
    def grasp_in_target(self) -> NDArray[np.float64]:
        """(3,) the grasp point in the target frame, m."""
        return self.target_rotation.T @ (np.asarray(self.grasp_point)
                                         - np.asarray(self.target_com))

    @property
    def boxes(self) -> tuple[BoxObstacle, BoxObstacle]:
        return (self.body, self.array)


def box_distance(point: NDArray[np.float64], box: BoxObstacle) -> float:
    """Distance of ``point`` (box frame) to the box, m (0 inside)."""
    local = np.asarray(point, dtype=float) - np.asarray(box.center)
    half = np.asarray(box.size) / 2.0
    return float(np.linalg.norm(local - np.clip(local, -half, half)))


#: Paper 003's four cases (Table 5 x the two base modes), by name.
def paper_case(name: str) -> CaptureScenario:
    """``cooperative_flying``, ``cooperative_floating``, ``noncooperative_flying`` or
    ``noncooperative_floating``: Table 5's target in the named base mode."""
    target, _, mode = name.partition('_')
    require(target in ('cooperative', 'noncooperative') and mode in ('flying', 'floating'),
            'case', f'unknown case {name!r}')
    scenario = CaptureScenario(base_mode='free_flying' if mode == 'flying' else 'free_floating')
    if target == 'cooperative':
        return scenario
    return replace(scenario, target_com=(0.85, -1.0, 0.85), target_attitude_deg=(0.0, 0.0, 0.0),
                   target_velocity=(0.0, 0.1, 0.0), target_omega_deg=(0.5, 1.0, 0.0),
                   grasp_point=(0.75, -1.0, 1.05),
                   body=BoxObstacle('body', (0.4, 0.5, 0.6), (0.22, 0.0, 0.0)),
                   array=BoxObstacle('array', (0.4, 1.0, 0.02), (0.22, -0.75, 0.0)))


@dataclass(frozen=True)
class Randomisation:
    """Per-episode ranges around a case (uniform; the paper gives none: README).

    :param com: m, each axis of the centre of mass in [-x, x] around the case's.
    :param attitude_deg: deg, each Euler angle in [-x, x] around the case's.
    :param speed: (2,) m/s, the drift speed along the case's drift direction (none at rest).
    :param cross_speed: m/s, each other axis in [-x, x] (a drifting case only).
    :param omega_deg: (2,) deg/s, each body-rate component (a drifting case only).
    :param grasp: m, the grasp point moved in [-x, x] along the target's x and y axes.
    """

    com: float = 0.1
    attitude_deg: float = 10.0
    speed: tuple[float, float] = (0.05, 0.15)
    cross_speed: float = 0.02
    omega_deg: tuple[float, float] = (0.0, 1.5)
    grasp: float = 0.05


def sample_scenario(rng: np.random.Generator, randomisation: Randomisation | None = None,
                    base: CaptureScenario | None = None) -> CaptureScenario:
    """One episode drawn around ``base``; a draw that starts in contact is drawn again."""
    rnd = randomisation or Randomisation()
    base = base or CaptureScenario()
    drifting = bool(np.any(np.asarray(base.target_velocity) != 0.0))
    for _ in range(100):
        com = np.asarray(base.target_com) + rng.uniform(-rnd.com, rnd.com, 3)
        attitude = np.asarray(base.target_attitude_deg) + rng.uniform(
            -rnd.attitude_deg, rnd.attitude_deg, 3)
        velocity, omega = np.zeros(3), np.zeros(3)
        if drifting:
            direction = np.asarray(base.target_velocity) / np.linalg.norm(base.target_velocity)
            velocity = direction * rng.uniform(*rnd.speed)
            velocity += (np.eye(3) - np.outer(direction, direction)) @ rng.uniform(
                -rnd.cross_speed, rnd.cross_speed, 3)
            omega = rng.uniform(*rnd.omega_deg, 3)
        grasp_t = base.grasp_in_target + np.array([*rng.uniform(-rnd.grasp, rnd.grasp, 2), 0.0])
        rotation = Rotation.from_euler('ZYX', attitude, degrees=True).as_matrix()
        try:
            drawn = replace(base, target_com=tuple(com.tolist()),
                            target_attitude_deg=tuple(attitude.tolist()),
                            target_velocity=tuple(velocity.tolist()),
                            target_omega_deg=tuple(omega.tolist()),
                            grasp_point=tuple((com + rotation @ grasp_t).tolist()))
            check_clear_start(drawn)
        except ValueError:
            continue
        return drawn
    raise ValueError('randomisation: 100 draws in a row started in contact')


def collision_scene(scenario: CaptureScenario,
                    servicer: ServicerConfig | None = None) -> CollisionScene:
    """The arm, base and target boxes of ``scenario`` (for ``servicer``, default the plant's)."""
    config = servicer or scenario.servicer
    return CollisionScene(load_urdf_model(config), resolve_urdf(config.urdf),
                          obstacles=scenario.boxes)


def initial_configuration(scenario: CaptureScenario) -> NDArray[np.float64]:
    """The servicer's ``q0``: base centre of mass below the mount, joints ``Q0``."""
    return ServicerModel(scenario.servicer).configuration((0.0, 0.0, -MOUNT_HEIGHT), joints=Q0)


def target_pose0(scenario: CaptureScenario) -> pin.SE3:
    return pin.SE3(scenario.target_rotation, np.asarray(scenario.target_com, dtype=float))


@cache
def _start_scene(base_mode: str, boxes: tuple[BoxObstacle, BoxObstacle]) -> CollisionScene:
    # One scene per geometry: sampling checks every draw (building one is ~10 ms).
    return collision_scene(CaptureScenario(base_mode=base_mode, body=boxes[0], array=boxes[1]))


def check_clear_start(scenario: CaptureScenario) -> None:
    """A ValueError naming the obstacle (``obstacles.body``...) that overlaps the arm at start."""
    scene = _start_scene(scenario.base_mode, scenario.boxes)
    scene.check_clear(scene.update(initial_configuration(scenario), target_pose0(scenario)))


def episode_setup(scenario: CaptureScenario) -> EpisodeSetup:
    """Resolve a scenario into the sections every block of the episode needs."""
    sc = scenario
    check_clear_start(sc)
    q0 = initial_configuration(sc)
    quaternion = pin.Quaternion(sc.target_rotation).coeffs()
    return EpisodeSetup(
        plant=PlantSetup(PlantConfig(sc.servicer, sc.dt), tuple(q0.tolist()),
                         (0.0,) * (q0.size - 1), sc.duration),
        target=TargetSetup(
            TargetConfig(geometry=sc.target_inertia_proxy, position=sc.target_com,
                         quaternion=tuple(quaternion.tolist()),
                         angular_velocity=tuple(np.deg2rad(sc.target_omega_deg).tolist()),
                         linear_velocity=sc.target_velocity),
            grasp_point=tuple(sc.grasp_in_target.tolist()), standoff=0.0, period=sc.monitor_dt),
        navigation=NavigationSetup(
            NavNoiseConfig(servicer_period=sc.dt, target_period=sc.monitor_dt), 0),
        controller=ControllerSetup(sc.ctc, base_position=(0.0, 0.0, -MOUNT_HEIGHT),
                                   arm_q0=Q0, rate_hz=sc.controller_rate_hz,
                                   setpoint_period=sc.guidance_period),
        guidance=GuidanceSetup(period=sc.guidance_period, model=sc.ctc.model,
                               nominal_joints=Q0, arm_q0=Q0, task=CaptureTask.name),
        monitor=MonitorSetup(CaptureTask.name, Thresholds(sc.capture_radius, 180.0, sc.monitor_dt),
                             sc.duration, sc.monitor_dt, sc.guidance_period,
                             sc.min_singular_value, sc.servicer),
    )


def capture_errors(base_rotation: NDArray[np.float64], ee: pin.SE3,
                   goal: pin.SE3) -> PoseErrors:
    """The ee's distance to the grasp point as every error field (attitude is not judged)."""
    distance = float(np.linalg.norm(goal.translation - ee.translation))
    return PoseErrors(distance, 0.0, 0.0, distance)


# --- reachability (a necessary condition, obstacles ignored) ------------------------------------
def arm_ik(point: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    """The (up to four) joint solutions putting the ee at ``point`` (mount frame), or ``[]``
    beyond reach. Table 1's DH: ``x = r cos q1``, ``y = r sin q1``, ``r = a2 c2 + a3 c23``,
    ``z = d1 + a2 s2 + a3 s23``."""
    x, y, z = point
    rho, height = float(np.hypot(x, y)), float(z - D1)
    solutions = []
    for q1, r in ((np.arctan2(y, x), rho), (np.arctan2(y, x) + np.pi, -rho)):
        cos3 = (r * r + height * height - A2 * A2 - A3 * A3) / (2 * A2 * A3)
        if abs(cos3) > 1.0:
            return []
        for q3 in (np.arccos(cos3), -np.arccos(cos3)):
            q2 = np.arctan2(height, r) - np.arctan2(A3 * np.sin(q3), A2 + A3 * np.cos(q3))
            solutions.append(np.array([q1, q2, q3]))
    return solutions


def reachable(scenario: CaptureScenario, step: float = 0.1) -> bool:
    """Can the arm, at its rate limit, bring the ee within the capture radius of the moving
    grasp point before the time limit, in a configuration clear of every obstacle? A necessary
    condition (base fixed, the path there not checked).

    The target's path is integrated with a constant angular velocity (the torque-free
    motion's first order over 20 s at <= 1.5 deg/s). At each time ``t`` on a ``step`` grid the
    nearest point of the arm's workspace ball to the grasp point is solved for (:func:`arm_ik`,
    all four branches); ``t`` counts when the grasp point is within the capture radius of it,
    some branch is clear of the base, the target and itself there (a 3-DOF arm has no other
    posture for that ee position: a branch whose forearm cuts the body cannot capture), and
    the slowest joint's travel from ``Q0`` (wrapped) takes at most ``t``.
    """
    sc = scenario
    rotation0, com0 = sc.target_rotation, np.asarray(sc.target_com)
    omega_world = rotation0 @ np.deg2rad(sc.target_omega_deg)
    shoulder = np.array([0.0, 0.0, D1])
    reach = A2 + A3 - 1e-9
    scene = _start_scene(sc.base_mode, sc.boxes)
    q = initial_configuration(sc)
    for t in np.arange(0.0, sc.duration + 1e-9, step):
        rotation = Rotation.from_rotvec(omega_world * t).as_matrix() @ rotation0
        com = com0 + np.asarray(sc.target_velocity) * t
        grasp = com + rotation @ sc.grasp_in_target
        offset = grasp - shoulder
        distance = float(np.linalg.norm(offset))
        if distance - reach > sc.capture_radius:
            continue
        aim = shoulder + offset * min(1.0, reach / distance)
        for joints in arm_ik(aim):
            travel = np.abs((joints - np.asarray(Q0) + np.pi) % (2 * np.pi) - np.pi)
            if travel.max() / sc.joint_rate_limit > t + 1e-9:
                continue
            q[7:] = joints
            if not scene.update(q, pin.SE3(rotation, com)).collision:
                return True
    return False


@dataclass(frozen=True)
class CaptureTask:
    """Paper 003's task on the episode loop (see :class:`~episode_loop.core.task.Task`)."""

    name: str = 'capture'
    scenario_type: type = CaptureScenario
    randomisation_type: type = Randomisation

    def sample(self, rng: np.random.Generator, randomisation: Randomisation | None = None,
               base: CaptureScenario | None = None) -> CaptureScenario:
        return sample_scenario(rng, randomisation, base)

    def setup(self, scenario: CaptureScenario) -> EpisodeSetup:
        return episode_setup(scenario)

    def errors(self, base_rotation: NDArray[np.float64], ee: pin.SE3,
               goal: pin.SE3) -> PoseErrors:
        return capture_errors(base_rotation, ee, goal)


TASK = CaptureTask()
