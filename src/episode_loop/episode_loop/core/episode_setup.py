"""One episode resolved into what each block needs: the contract between in-process and graph.

:class:`EpisodeSetup` has one section per node of the ROS graph (plant, target, navigation,
controller, guidance, monitor). A task turns its scenario into these sections; the in-process
loop (:class:`~episode_loop.core.loop.EpisodeSim`) builds itself from them and every node reads
its own section of the same episode file, so both compositions start from identical numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ctc_controller.core.ctc import ControllerSetup
from navigation.core.measurement import NavigationSetup
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.plant import PlantSetup
from spacegnc_util.core.validation import (
    require,
    require_choice,
    require_non_negative,
    require_positive,
)
from target_sim.core.geometry import TargetGeometry
from target_sim.core.setup import TargetSetup

from .pose_errors import Thresholds

GUIDANCE_KINDS = ('dls', 'dls_aware', 'policy')


@dataclass(frozen=True)
class TargetShape:
    """The target's collision shapes, placed from the goal (``oMee = oMt * tMg * gMee``, see
    ``target_sim.core.grasp``): what the safety filter keeps the arm clear of and what the
    monitor measures the arm's clearance to (:mod:`.clearance`).

    :param target: the target's geometry (as the target section's).
    :param grasp_point: (3,) the grasp point in the target frame, m.
    :param standoff: the goal's distance in front of the grasp point, m.
    """

    target: TargetGeometry = field(default_factory=TargetGeometry)
    grasp_point: tuple[float, float, float] = (-0.25, 0.0, 0.0)
    standoff: float = 0.4

    def __post_init__(self) -> None:
        require_non_negative('standoff', self.standoff)


@dataclass(frozen=True)
class SafetySetup:
    """The safety filter behind the guidance law (issue 15; ``drl_guidance.core.safety_filter``).

    :param enabled: filter the law's command (off: it goes out unchanged).
    :param margin: m, the clearance every arm-target and arm-base pair keeps.
    :param shape: the target it keeps the arm clear of.
    """

    enabled: bool = False
    margin: float = 0.03
    shape: TargetShape = field(default_factory=TargetShape)

    def __post_init__(self) -> None:
        require_non_negative('safety.margin', self.margin)


@dataclass(frozen=True)
class GuidanceSetup:
    """What the ``guidance`` node needs (the laws themselves live in ``drl_guidance``).

    :param kind: ``dls`` (the classical baseline), ``dls_aware`` (the same, told the joints'
        health: paper 002's failure-aware baseline) or ``policy`` (a learned policy file).
    :param policy_file: the policy file of kind ``policy``.
    :param period: guidance sample time, s (papers: 0.3).
    :param model: the kinematic model guidance uses (the controller's, not the plant's).
    :param nominal_joints: (n,) null-space target, rad.
    :param arm_q0: (n,) the set-point the first segment starts from, rad.
    :param task: the episode's task (``ppo`` names the policy shipped for it).
    :param setpoint_leak: 1/s, the set-point anti-windup around whichever law guides (0: off;
        paper 001's unknown held target: see ``drl_guidance.core.setpoint_leak``).
    :param safety: the safety filter behind the law (off by default).
    """

    kind: str = 'dls'
    policy_file: str = ''
    period: float = 0.3
    model: ServicerConfig = field(default_factory=ServicerConfig)
    nominal_joints: tuple[float, ...] = ()
    arm_q0: tuple[float, ...] = ()
    setpoint_leak: float = 0.0
    task: str = 'motion_sync'
    safety: SafetySetup = field(default_factory=SafetySetup)

    def __post_init__(self) -> None:
        require_choice('kind', self.kind, GUIDANCE_KINDS)
        require_non_negative('setpoint_leak', self.setpoint_leak)
        require_positive('period', self.period)
        require(self.kind != 'policy' or bool(self.policy_file), 'policy_file',
                'kind policy needs a policy file')


@dataclass(frozen=True)
class MonitorSetup:
    """What ``episode_monitor`` needs to judge the episode.

    :param task: the task whose errors are judged (:func:`episode_loop.tasks.get_task`).
    :param thresholds: success region and hold time.
    :param duration: episode length, s.
    :param period: error sampling period, s.
    :param check_period: period of the singularity check, s.
    :param min_singular_value: singular-configuration stop threshold.
    :param servicer: the true servicer (for the GJM and the clearance).
    :param clearance: measure the arm's clearance to the target and its base at every check
        (:mod:`.clearance`; off for the tasks whose arm holds the target).
    :param shape: the target those clearances are to.
    """

    task: str = 'motion_sync'
    thresholds: Thresholds = field(default_factory=Thresholds)
    duration: float = 420.0
    period: float = 0.1
    check_period: float = 0.3
    min_singular_value: float = 0.02
    servicer: ServicerConfig = field(default_factory=ServicerConfig)
    clearance: bool = False
    shape: TargetShape = field(default_factory=TargetShape)

    def __post_init__(self) -> None:
        for name in ('duration', 'period', 'check_period'):
            require_positive(name, getattr(self, name))


@dataclass(frozen=True)
class EpisodeSetup:
    """All sections of one episode (the episode file the graph's nodes read)."""

    plant: PlantSetup = field(default_factory=PlantSetup)
    target: TargetSetup = field(default_factory=TargetSetup)
    navigation: NavigationSetup = field(default_factory=NavigationSetup)
    controller: ControllerSetup = field(default_factory=ControllerSetup)
    guidance: GuidanceSetup = field(default_factory=GuidanceSetup)
    monitor: MonitorSetup = field(default_factory=MonitorSetup)

    @property
    def ticks_per_sample(self) -> int:
        """Control ticks per monitor sample."""
        return int(round(self.monitor.period / self.plant.config.dt))

    @property
    def samples_per_step(self) -> int:
        """Monitor samples per guidance step."""
        return int(round(self.guidance.period / self.monitor.period))
