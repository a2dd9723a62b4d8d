"""The guidance law an episode's guidance section names: built fresh, or chosen by name."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from spacegnc_util.core.validation import require

from .classical import DlsConfig, DlsGuidance
from .pair_rates import target_clearance
from .policy_check import LoadedPolicy
from .safety_filter import FilteredGuidance, SafetyFilter, SafetyFilterConfig
from .setpoint_leak import SetpointLeak

Guidance = Callable[[NavState], NDArray[np.float64]]

#: The suffix of a policy file that onnxruntime serves (any other is a torch policy file).
ONNX_SUFFIX = '.onnx'
#: A guidance name's suffix that puts the safety filter behind the law.
FILTER_SUFFIX = '+filter'
#: The tasks whose guidance the safety filter may guard: the arm must stay off the target
#: (post-grasp's arm holds it; capture builds its own filter).
FILTERED_TASKS = ('motion_sync',)


def load_any_policy(path: str | Path) -> LoadedPolicy:
    """The policy in ``path``: an ``.onnx`` file with onnxruntime (torch is not imported), any
    other with torch (:func:`.policy.load_policy`)."""
    if Path(path).suffix.lower() == ONNX_SUFFIX:
        from .onnx_policy import load_onnx_policy
        return load_onnx_policy(path)
    from .policy import load_policy  # torch only where it is used
    return load_policy(path)


def build_guidance(setup: GuidanceSetup) -> Guidance:
    """A fresh guidance law (the learned ones keep state: build one per episode), behind the
    safety filter when ``setup.safety`` is enabled."""
    if setup.kind == 'policy':
        from .policy_check import PolicyGuidance
        policy = load_any_policy(setup.policy_file)
        law, rate_limit = (PolicyGuidance(policy, setup.model, SetpointLeak.of(setup)),
                           policy.max_joint_rate)
    else:
        law = DlsGuidance(DlsConfig(model=setup.model, setpoint_leak=setup.setpoint_leak,
                                    failure_aware=setup.kind == 'dls_aware'),
                          np.array(setup.nominal_joints) if setup.nominal_joints else None,
                          setup.arm_q0 or None, setup.period)
        rate_limit = law.config.max_joint_rate
    if not setup.safety.enabled:
        return law
    config = SafetyFilterConfig(margin=setup.safety.margin, rate_limit=rate_limit)
    return FilteredGuidance(law, SafetyFilter(target_clearance(setup), config))


def select_guidance(setup: GuidanceSetup, guidance: str) -> GuidanceSetup:
    """``setup`` with the guidance law named by ``guidance``.

    ``classical`` (damped least squares), ``classical_aware`` (the same without the columns
    of the joints the plant's health reports locked), ``ppo`` (the policy shipped for the
    setup's task) or the path of a policy file (``.onnx``: served by onnxruntime); a policy is
    loaded here once and checked against the setup's arm (its digest, one action per joint, its
    rate bound) and, for a task of ``TRAINED_FOR_TASK``, against the task it was trained for,
    so a bad file fails before any episode. Any of them with ``+filter``: behind the safety
    filter (:func:`with_safety_filter`).
    """
    if guidance.endswith(FILTER_SUFFIX):
        return with_safety_filter(select_guidance(setup, guidance.removesuffix(FILTER_SUFFIX)))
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


def with_safety_filter(setup: GuidanceSetup) -> GuidanceSetup:
    """``setup`` with its safety filter on; a ValueError naming ``guidance`` for a task whose arm
    touches the target by design."""
    require(setup.task in FILTERED_TASKS, 'guidance', f'the safety filter keeps the arm off '
            f'the target; the {setup.task} task does not (filtered tasks: '
            f'{", ".join(FILTERED_TASKS)})')
    return replace(setup, safety=replace(setup.safety, enabled=True))
