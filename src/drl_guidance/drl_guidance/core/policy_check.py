"""What every policy runtime shares, without torch: the metadata's checks, the fit to the task,
and the guidance callable.

A policy reaches the loop from a torch policy file (:mod:`.policy`) or an ONNX file
(:mod:`.onnx_policy`, onnxruntime, so the guidance node can serve it without importing torch).
Both carry the same metadata (``observation_size``, ``action_size``, ``hidden``,
``activation``, ``max_joint_rate``, provenance) and are checked here the same way, so a policy
fits the task whichever runtime acts with it.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel

from .observation import build_observation, observation_layout, observation_size
from .setpoint_leak import SetpointLeak

POLICIES = Path(__file__).resolve().parents[1] / 'policies'
#: The PPO policy shipped for each task (``guidance: ppo`` in an episode of that task).
SHIPPED_POLICIES = {'motion_sync': POLICIES / 'motion_sync_ppo.pt',
                    'post_grasp': POLICIES / 'post_grasp_ppo.pt'}
#: Motion synchronisation's, the first and the one other tasks start from (``--init ppo``).
SHIPPED_POLICY = SHIPPED_POLICIES['motion_sync']
#: Tasks whose learned guidance must have been trained for them (``meta.trained_by``): a
#: motion-synchronisation policy has learnt another goal, and would fly a grasped target with
#: the same observation size. Motion synchronisation takes ``joint_failure``'s policies too (the
#: same task, with locks).
TRAINED_FOR_TASK = ('post_grasp',)
#: The activations an actor's hidden layers may use (names as in the metadata).
ACTIVATION_NAMES = ('relu', 'tanh')
#: What follows the actor's last layer (optional ``meta.output``; ``linear`` when absent).
OUTPUTS = ('linear', 'tanh')
#: The widest hidden layer a policy file may ask for (the shipped one is 300 wide).
MAX_HIDDEN = 4096
#: The metadata every policy file carries.
REQUIRED_META = ('observation_size', 'action_size', 'hidden', 'activation', 'max_joint_rate')


@dataclass(frozen=True)
class LoadedPolicy:
    """A loaded policy of any runtime: the file's metadata, the file, and its mean action."""

    meta: dict[str, Any]
    path: Path

    @property
    def max_joint_rate(self) -> float:
        return float(self.meta['max_joint_rate'])

    @property
    def failure_context(self) -> bool:
        """Trained on the observation with the failed-joint one-hot (paper 002 future work)."""
        return self.meta['observation_size'] == observation_size(True)

    def mean(self, observation: NDArray[np.float32]) -> NDArray[np.float32]:
        """The actor's output (n,) for one observation, before the clip (the runtime's)."""
        raise NotImplementedError

    def act(self, observation: NDArray[np.float32]) -> NDArray[np.float64]:
        """The mean action (n,), clipped to [-1, 1]."""
        return np.clip(self.mean(observation).astype(np.float64), -1.0, 1.0)

    def single_threaded(self) -> None:
        """Act on one thread from now on (a guidance shares its cores with the simulation)."""


P = TypeVar('P')


def read_once_per_version(read: Callable[[Path], P]) -> Callable[[str | Path], P]:
    """``read(path)`` run once per version of the file (inode, mtime, size), a missing file
    named: campaigns build a guidance per episode, and ``select_guidance`` checks the file
    before the node or the campaign builds from it."""
    @functools.lru_cache(maxsize=8)
    def cached(path: Path, _inode: int, _mtime_ns: int, _size: int) -> P:
        return read(path)

    @functools.wraps(read)
    def load(path: str | Path) -> P:
        path = Path(path)
        if not path.is_file():
            raise ValueError(f'policy_file {path}: no such file')
        stat = path.stat()
        return cached(path, stat.st_ino, stat.st_mtime_ns, stat.st_size)

    return load


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def check_meta(where: str, meta: dict[str, Any]) -> None:
    """The metadata's own sense: keys, types, ranges, this guidance's observation. A ValueError
    starts with ``where`` and names the field."""
    for key in REQUIRED_META:
        if key not in meta:
            raise ValueError(f'{where}: meta.{key} is missing')
    sizes = {observation_size(False): False, observation_size(True): True}
    if meta['observation_size'] not in sizes:
        raise ValueError(f'{where}: meta.observation_size is {meta["observation_size"]}, '
                         f'this guidance builds {" or ".join(map(str, sizes))}')
    layout = [block.name for block in observation_layout(sizes[meta['observation_size']])]
    if 'observation_layout' in meta and list(meta['observation_layout']) != layout:
        raise ValueError(f'{where}: meta.observation_layout is {meta["observation_layout"]}, '
                         f'this guidance builds {layout}')
    if not _is_int(meta['action_size']) or meta['action_size'] < 1:
        raise ValueError(f'{where}: meta.action_size must be an integer >= 1, got '
                         f'{meta["action_size"]!r}')
    hidden = meta['hidden']
    if not isinstance(hidden, (list, tuple)) or not hidden or not all(
            _is_int(h) and 1 <= h <= MAX_HIDDEN for h in hidden):
        raise ValueError(f'{where}: meta.hidden must list layer widths in 1..{MAX_HIDDEN}, '
                         f'got {hidden!r}')
    if meta['activation'] not in ACTIVATION_NAMES:
        raise ValueError(f'{where}: meta.activation {meta["activation"]!r} is not one of '
                         f'{sorted(ACTIVATION_NAMES)}')
    if meta.get('output', 'linear') not in OUTPUTS:
        raise ValueError(f'{where}: meta.output {meta["output"]!r} is not one of '
                         f'{sorted(OUTPUTS)}')
    rate = meta['max_joint_rate']
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not (
            math.isfinite(rate) and rate > 0.0):
        raise ValueError(f'{where}: meta.max_joint_rate must be a finite number > 0, got '
                         f'{rate!r}')


def check_fit(policy: LoadedPolicy, model: ServicerConfig) -> ServicerModel:
    """The servicer ``model``, once ``policy`` is checked to fit it: one action per arm joint,
    a joint-rate bound within every arm joint's velocity limit. A ValueError names the field."""
    servicer = ServicerModel(model)
    layout = servicer.layout
    where = f'policy_file {policy.path}'
    if policy.meta['action_size'] != layout.n_arm:
        raise ValueError(f'{where}: meta.action_size is {policy.meta["action_size"]}, the arm '
                         f'has {layout.n_arm} joints')
    limit = float(np.min(servicer.model.velocityLimit[layout.arm_v]))
    if policy.max_joint_rate > limit:
        raise ValueError(f'{where}: meta.max_joint_rate {policy.max_joint_rate} rad/s exceeds '
                         f"the arm's joint velocity limit {limit} rad/s")
    return servicer


def shipped_policy(task: str) -> Path:
    """The policy ``ppo`` names in an episode of ``task``; a ValueError if none is shipped."""
    if task not in SHIPPED_POLICIES:
        raise ValueError(f"no policy is shipped for the task {task!r} (ppo: "
                         f"{', '.join(SHIPPED_POLICIES)}); give a policy file")
    return SHIPPED_POLICIES[task]


def check_task(policy: LoadedPolicy, task: str) -> None:
    """A ValueError naming ``meta.trained_by`` unless ``policy`` was trained for ``task``
    (``spacegnc train <task>``): a motion-synchronisation policy has learnt another goal, and
    would fly a grasped target with the same observation size."""
    trained_by = str(policy.meta.get('trained_by', ''))
    if trained_by.split()[-1:] != [task]:
        raise ValueError(f'policy_file {policy.path}: meta.trained_by is {trained_by!r}, not '
                         f"'spacegnc train {task}' (a policy trained for another task)")


class PolicyGuidance:
    """Callable ``NavState -> desired joint rates (n,)``, rad/s, acting with the mean action.

    Keeps the rates it commanded last (the observation's last block), so build one per episode.

    :param leak: the episode's set-point anti-windup around the policy's rates (None: off).
    """

    def __init__(self, policy: LoadedPolicy, model: ServicerConfig,
                 leak: SetpointLeak | None = None) -> None:
        self.policy = policy
        self.leak = leak
        self.servicer = check_fit(policy, model)
        n = self.servicer.layout.n_arm
        self.last_rates = np.zeros(n)
        # One 33 x 300 x 300 x 300 x 7 forward pass a step: extra threads only contend with
        # the simulation (measured 0.23 ms with one thread, 5.6 ms with two on a loaded machine).
        policy.single_threaded()

    @property
    def uses_health(self) -> bool:
        """Whether it reads ``nav.failed_joints`` (the guidance node then joins the health)."""
        return self.policy.failure_context

    def __call__(self, nav: NavState) -> NDArray[np.float64]:
        rate = self.policy.max_joint_rate
        observation = build_observation(nav, self.servicer, self.last_rates,
                                        max_joint_rate=rate,
                                        failure_context=self.policy.failure_context)
        rates = self.policy.act(observation) * rate
        if self.leak is not None:
            rates = self.leak.apply(rates, nav.joints, rate)
        self.last_rates = rates
        return rates.copy()
