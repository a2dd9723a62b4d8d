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
from .policy_check import LoadedPolicy
from .setpoint_leak import SetpointLeak

Guidance = Callable[[NavState], NDArray[np.float64]]

#: The suffix of a policy file that onnxruntime serves (any other is a torch policy file).
ONNX_SUFFIX = '.onnx'


def load_any_policy(path: str | Path) -> LoadedPolicy:
    """The policy in ``path``: an ``.onnx`` file with onnxruntime (torch is not imported), any
    other with torch (:func:`.policy.load_policy`)."""
    if Path(path).suffix.lower() == ONNX_SUFFIX:
        from .onnx_policy import load_onnx_policy
        return load_onnx_policy(path)
    from .policy import load_policy  # torch only where it is used
    return load_policy(path)


def build_guidance(setup: GuidanceSetup) -> Guidance:
    """A fresh guidance law (the learned ones keep state: build one per episode)."""
    if setup.kind == 'policy':
        from .policy_check import PolicyGuidance
        return PolicyGuidance(load_any_policy(setup.policy_file), setup.model,
                              SetpointLeak.of(setup))
    return DlsGuidance(DlsConfig(model=setup.model, setpoint_leak=setup.setpoint_leak,
                                 failure_aware=setup.kind == 'dls_aware'),
                       np.array(setup.nominal_joints) if setup.nominal_joints else None,
                       setup.arm_q0 or None, setup.period)


def select_guidance(setup: GuidanceSetup, guidance: str) -> GuidanceSetup:
    """``setup`` with the guidance law named by ``guidance``.

    ``classical`` (damped least squares), ``classical_aware`` (the same without the columns
    of the joints the plant's health reports locked), ``ppo`` (the policy shipped for the
    setup's task) or the path of a policy file (``.onnx``: served by onnxruntime); a policy is
    loaded here once and checked against the setup's arm (its digest, one action per joint, its
    rate bound) and, for a task of ``TRAINED_FOR_TASK``, against the task it was trained for,
    so a bad file fails before any episode.
    """
    if guidance in ('classical', 'classical_aware'):
        kind = 'dls' if guidance == 'classical' else 'dls_aware'
        return replace(setup, kind=kind, policy_file='')
    from .policy_check import TRAINED_FOR_TASK, check_fit, check_task, shipped_policy
    path = (shipped_policy(setup.task) if guidance == 'ppo'
            else Path(guidance).expanduser()).resolve()
    policy = load_any_policy(path)
    check_fit(policy, setup.model)
    if setup.task in TRAINED_FOR_TASK:
        check_task(policy, setup.task)
    return replace(setup, kind='policy', policy_file=str(path))
