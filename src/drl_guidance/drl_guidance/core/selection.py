"""The guidance law an episode's guidance section names: built fresh, or chosen by name."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray

from .classical import DlsConfig, DlsGuidance

Guidance = Callable[[NavState], NDArray[np.float64]]


def build_guidance(setup: GuidanceSetup) -> Guidance:
    """A fresh guidance law (the learned ones keep state: build one per episode)."""
    if setup.kind == 'policy':
        from .policy import PolicyGuidance, load_policy  # torch only where it is used
        return PolicyGuidance(load_policy(setup.policy_file), setup.model)
    return DlsGuidance(DlsConfig(model=setup.model, setpoint_leak=setup.setpoint_leak,
                                 failure_aware=setup.kind == 'dls_aware'),
                       np.array(setup.nominal_joints) if setup.nominal_joints else None,
                       setup.arm_q0 or None, setup.period)


def select_guidance(setup: GuidanceSetup, guidance: str) -> GuidanceSetup:
    """``setup`` with the guidance law named by ``guidance``.

    ``classical`` (damped least squares), ``classical_aware`` (the same without the columns
    of the joints the plant's health reports locked), ``ppo`` (the policy shipped with the
    package) or the
    path of a policy file; a policy is loaded here once and checked against the setup's arm
    (its digest, one action per joint, its rate bound), so a bad file fails before any episode.
    """
    if guidance in ('classical', 'classical_aware'):
        kind = 'dls' if guidance == 'classical' else 'dls_aware'
        return replace(setup, kind=kind, policy_file='')
    from .policy import SHIPPED_POLICY, check_fit, load_policy
    path = SHIPPED_POLICY if guidance == 'ppo' else Path(guidance).expanduser().resolve()
    check_fit(load_policy(path), setup.model)
    return replace(setup, kind='policy', policy_file=str(path))
