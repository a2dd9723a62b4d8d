"""The motion-synchronisation task (paper 000): the ee held in front of a tumbling target.

The first task on the episode loop (:mod:`episode_loop.core.loop`): its scenario, paper 000's
randomisation, the scenario resolved into the episode's sections, and the papers' errors
(:func:`~episode_loop.core.pose_errors.pose_errors`). Joint failures (paper 002) are this task
with ``locks``.

Scenario geometry (world frame = base frame at t = 0): the base sits at the origin (plus an
initial offset), the target centre of mass at ``(target_distance, 0, 0)`` spinning about its
major axis, the world x axis, at ``omega_trg + omega_err``; the base holds its station and spins
at ``omega_trg`` about its own x axis (the "synchronised" base: both bodies turn about one line,
so the grasp point is still in the base frame unless ``omega_err != 0``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin
from ctc_controller.core.ctc import ControllerSetup, CtcConfig
from navigation.core.measurement import NavigationSetup, NavNoiseConfig
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from space_manipulator_dynamics.core.plant import JointLock, PlantConfig, PlantSetup
from spacegnc_util.core.validation import require, require_positive
from target_sim.core.dynamics import TargetConfig
from target_sim.core.geometry import TargetGeometry
from target_sim.core.setup import TargetSetup

from ..core.episode_setup import (
    EpisodeSetup,
    GuidanceSetup,
    MonitorSetup,
    SafetySetup,
    TargetShape,
)
from ..core.pose_errors import PoseErrors, pose_errors
from .common import EpisodeTiming, check_vector

#: Initial arm joints of papers 001/002, deg.
Q_M0_DEG = (0.0, 285.0, 0.0, 210.0, 0.0, 75.0, 0.0)


@dataclass(frozen=True)
class MotionSyncScenario(EpisodeTiming):
    """Everything that defines one episode; sampled per episode by :func:`sample_scenario`.

    :param omega_trg_deg: target spin about its major axis, deg/s (paper 000: [-3, 3]).
    :param omega_err_deg: target spin minus the base's synchronisation rate, deg/s.
    :param base_offset: (3,) initial base position error from its station, world, m.
    :param joint_offsets_deg: (7,) initial joints minus ``Q_M0_DEG``, deg.
    :param grasp_point: (2,) grasp point ``(y, z)`` on the target face, target frame, m.
    :param target: target geometry (radius, mass, ...).
    :param target_distance: base to target centre of mass at t = 0, along x, m.
    :param standoff: ee goal distance in front of the grasp point, m (paper 000: 0.4).
    :param duration: episode length, s (paper 000: 420).
    :param controller_rate_hz: control (and servicer integration) rate, Hz.
    :param monitor_rate_hz: rate of the error series, and of the target's integration (a
        torque-free body turning at a few deg/s: RK4 at 0.1 s is exact to ~1e-12).
    :param guidance_period: guidance sample time, s (papers: 0.3).
    :param min_singular_value: stop when the GJM's smallest singular value drops below it.
    :param thresholds: the success region.
    :param servicer: the true servicer (payload, base mode).
    :param ctc: controller gains, limits and model.
    :param locks: joint failures (paper 002): joint 1..7 locked at its angle at ``time`` s
        (0: from the start, as in the paper; any time before ``duration``: mid-episode).
    :param navigation: measurement models between the true states and guidance / control.
    :param nav_seed: seed of their noise.
    """

    omega_trg_deg: float = 1.0
    omega_err_deg: float = 0.0
    base_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    joint_offsets_deg: tuple[float, ...] = (0.0,) * 7
    grasp_point: tuple[float, float] = (0.0, 0.0)
    target: TargetGeometry = field(default_factory=TargetGeometry)
    target_distance: float = 3.25
    standoff: float = 0.4
    servicer: ServicerConfig = field(default_factory=ServicerConfig)
    ctc: CtcConfig = field(default_factory=CtcConfig)
    locks: tuple[JointLock, ...] = ()
    navigation: NavNoiseConfig = field(default_factory=NavNoiseConfig)
    nav_seed: int = 0

    def __post_init__(self) -> None:
        for name in ('omega_trg_deg', 'omega_err_deg'):
            require(bool(np.isfinite(getattr(self, name))), name, 'must be finite')
        require(self.servicer.payload.kind != 'spherical', 'servicer.payload.kind',
                "a ball-jointed payload is post_grasp's (paper 001): this task judges the ee, "
                'which carries none or a rigid one')
        check_vector('base_offset', self.base_offset, 3)
        check_vector('joint_offsets_deg', self.joint_offsets_deg, len(Q_M0_DEG))
        check_vector('grasp_point', self.grasp_point, 2)
        require(float(np.hypot(*self.grasp_point)) <= self.target.radius, 'grasp_point',
                f'{self.grasp_point} is off the target face (radius {self.target.radius} m)')
        require_positive('target_distance', self.target_distance)
        require(self.standoff >= 0.0, 'standoff', 'must be >= 0')
        self.check_timing()
        for i, lock in enumerate(self.locks):
            require(isinstance(lock, JointLock), f'locks[{i}]', f'expected a lock, got {lock!r}')
            require(lock.joint <= len(Q_M0_DEG), f'locks[{i}].joint',
                    f'must be an arm joint 1..{len(Q_M0_DEG)}, got {lock.joint}')
            require(lock.time < self.duration, f'locks[{i}].time',
                    f'must be before the end of the episode ({self.duration:g} s), '
                    f'got {lock.time:g}')


@dataclass(frozen=True)
class Randomisation:
    """Per-episode ranges of paper 000 (uniform)."""

    omega_trg_deg: tuple[float, float] = (-3.0, 3.0)
    omega_err_deg: tuple[float, float] = (0.0, 0.0)
    base_offset: float = 0.25            # m, each axis in [-x, x]
    joint_offset_deg: float = 15.0       # deg, each joint in [-x, x]
    grasp_radius_fraction: float = 0.6   # grasp point uniform on this share of the face radius
    target_radius: tuple[float, float] | None = None   # m; None keeps the nominal


def sample_scenario(rng: np.random.Generator, randomisation: Randomisation | None = None,
                    base: MotionSyncScenario | None = None) -> MotionSyncScenario:
    """Draw one episode's conditions from ``rng`` around ``base``."""
    rnd = randomisation or Randomisation()
    base = base or MotionSyncScenario()
    target = base.target
    if rnd.target_radius is not None:
        target = replace(target, radius=float(rng.uniform(*rnd.target_radius)))
    rho = rnd.grasp_radius_fraction * target.radius * np.sqrt(rng.uniform())
    phi = rng.uniform(0.0, 2.0 * np.pi)
    return replace(
        base,
        omega_trg_deg=float(rng.uniform(*rnd.omega_trg_deg)),
        omega_err_deg=float(rng.uniform(*rnd.omega_err_deg)),
        base_offset=tuple(rng.uniform(-rnd.base_offset, rnd.base_offset, 3).tolist()),
        joint_offsets_deg=tuple(
            rng.uniform(-rnd.joint_offset_deg, rnd.joint_offset_deg, len(Q_M0_DEG)).tolist()),
        grasp_point=(float(rho * np.cos(phi)), float(rho * np.sin(phi))),
        target=target,
    )


def episode_setup(scenario: MotionSyncScenario) -> EpisodeSetup:
    """Resolve a scenario into the sections every block of the episode needs."""
    sc = scenario
    omega_base = float(np.deg2rad(sc.omega_trg_deg))
    omega_target = float(np.deg2rad(sc.omega_trg_deg + sc.omega_err_deg))
    joints0 = np.deg2rad(np.asarray(Q_M0_DEG) + np.asarray(sc.joint_offsets_deg))
    servicer = ServicerModel(sc.servicer)
    q0 = servicer.configuration(sc.base_offset, joints=joints0)
    v0 = np.zeros(servicer.nv)
    v0[3] = omega_base                        # the base spins with the target, about x
    arm_q0 = tuple(joints0.tolist())
    grasp_point = (sc.target.face_offset, *sc.grasp_point)
    shape = TargetShape(sc.target, grasp_point, sc.standoff)
    return EpisodeSetup(
        plant=PlantSetup(PlantConfig(sc.servicer, sc.dt, sc.locks), tuple(q0.tolist()),
                         tuple(v0.tolist()), sc.duration),
        target=TargetSetup(
            TargetConfig(geometry=sc.target, position=(sc.target_distance, 0.0, 0.0),
                         angular_velocity=(omega_target, 0.0, 0.0)),
            grasp_point=grasp_point, standoff=sc.standoff, period=sc.monitor_dt),
        navigation=NavigationSetup(
            replace(sc.navigation, servicer_period=sc.dt, target_period=sc.monitor_dt),
            sc.nav_seed),
        controller=ControllerSetup(sc.ctc, base_omega_world=(omega_base, 0.0, 0.0),
                                   arm_q0=arm_q0, rate_hz=sc.controller_rate_hz,
                                   setpoint_period=sc.guidance_period),
        guidance=GuidanceSetup(period=sc.guidance_period, model=sc.ctc.model,
                               nominal_joints=tuple(np.deg2rad(Q_M0_DEG).tolist()),
                               arm_q0=arm_q0,
                               safety=SafetySetup(shape=shape)),
        monitor=MonitorSetup(MotionSyncTask.name, sc.thresholds, sc.duration, sc.monitor_dt,
                             sc.guidance_period, sc.min_singular_value, sc.servicer,
                             clearance=True, shape=shape),
    )


class MotionSyncTask:
    """Paper 000's task on the episode loop (see :class:`~episode_loop.core.task.Task`)."""

    name = 'motion_sync'
    scenario_type = MotionSyncScenario
    randomisation_type = Randomisation

    def sample(self, rng: np.random.Generator, randomisation: Randomisation | None = None,
               base: MotionSyncScenario | None = None) -> MotionSyncScenario:
        return sample_scenario(rng, randomisation, base)

    def setup(self, scenario: MotionSyncScenario) -> EpisodeSetup:
        return episode_setup(scenario)

    def errors(self, base_rotation: NDArray[np.float64], ee: pin.SE3,
               goal: pin.SE3) -> PoseErrors:
        return pose_errors(base_rotation, ee, goal)


TASK = MotionSyncTask()
