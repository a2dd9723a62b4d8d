"""One episode resolved into what each block needs: the contract between in-process and graph.

:class:`EpisodeSetup` has one section per node of the ROS graph (plant, target, navigation,
controller, guidance, monitor). The in-process simulation builds itself from the same sections
the nodes read from the episode file, so both compositions start from identical numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from ctc_controller.core.ctc import ControllerSetup
from navigation.core.measurement import NavigationSetup
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.plant import PlantSetup
from space_manipulator_dynamics.core.validation import (
    require,
    require_choice,
    require_positive,
)
from target_sim.core.setup import TargetSetup

from .classical import DlsConfig, DlsGuidance
from .nav_state import NavState
from .task import Thresholds

GUIDANCE_KINDS = ('dls', 'policy')


@dataclass(frozen=True)
class GuidanceSetup:
    """What the ``guidance`` node needs.

    :param kind: ``dls`` (the classical baseline) or ``policy`` (a learned policy file).
    :param policy_file: the policy file of kind ``policy``.
    :param period: guidance sample time, s (papers: 0.3).
    :param dls: the baseline's settings.
    :param nominal_joints: (n,) null-space target, rad.
    :param arm_q0: (n,) the set-point the first segment starts from, rad.
    """

    kind: str = 'dls'
    policy_file: str = ''
    period: float = 0.3
    dls: DlsConfig = field(default_factory=DlsConfig)
    nominal_joints: tuple[float, ...] = ()
    arm_q0: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        require_choice('kind', self.kind, GUIDANCE_KINDS)
        require_positive('period', self.period)
        require(self.kind != 'policy' or bool(self.policy_file), 'policy_file',
                'kind policy needs a policy file')

    def build(self) -> Callable[[NavState], NDArray[np.float64]]:
        """A fresh guidance law (the learned ones keep state: build one per episode)."""
        if self.kind == 'policy':
            from .policy import PolicyGuidance, load_policy  # torch only where it is used
            return PolicyGuidance(load_policy(self.policy_file), self.dls.model)
        return DlsGuidance(self.dls, np.array(self.nominal_joints) if self.nominal_joints
                           else None)


def select_guidance(setup: GuidanceSetup, guidance: str) -> GuidanceSetup:
    """``setup`` with the guidance law named by ``guidance``.

    ``classical`` (damped least squares), ``ppo`` (the policy shipped with the package) or the
    path of a policy file; a policy is loaded once here, so a bad file fails before any episode.
    """
    if guidance == 'classical':
        return replace(setup, kind='dls', policy_file='')
    from .policy import SHIPPED_POLICY, load_policy
    path = SHIPPED_POLICY if guidance == 'ppo' else Path(guidance).expanduser().resolve()
    load_policy(path)
    return replace(setup, kind='policy', policy_file=str(path))


@dataclass(frozen=True)
class MonitorSetup:
    """What ``episode_monitor`` needs to judge the episode.

    :param thresholds: success region and hold time.
    :param duration: episode length, s.
    :param period: error sampling period, s.
    :param check_period: period of the singularity check, s.
    :param min_singular_value: singular-configuration stop threshold.
    :param servicer: the true servicer (for the GJM).
    """

    thresholds: Thresholds = field(default_factory=Thresholds)
    duration: float = 420.0
    period: float = 0.1
    check_period: float = 0.3
    min_singular_value: float = 0.02
    servicer: ServicerConfig = field(default_factory=ServicerConfig)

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
