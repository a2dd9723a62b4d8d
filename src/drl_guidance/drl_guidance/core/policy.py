"""Learned guidance policies on disk and in the loop: the actor network, its file, its guidance.

A policy file is one ``torch.save`` of plain data, read back with ``weights_only=True`` (no
pickled code runs on load)::

    {'format': 'spacegnc-policy/1',
     'meta': {'observation_size': 33, 'action_size': 7, 'hidden': [300, 300, 300],
              'activation': 'tanh', 'max_joint_rate': 0.06, ...provenance...,
              'digest': 'sha256:<hex>'},
     'actor': {<state_dict of ActorNetwork>}}

``meta.digest`` is the SHA-256 of the format, the rest of the metadata (canonical JSON) and every
actor tensor (name, dtype, shape, bytes): a file damaged on disk or in transit (bytes flipped in a
weight, the zip's entries do not check it) is refused at load, not flown. A digest is integrity,
not authorship: whoever can write a file can write its digest, so the loader also checks that
the policy fits the task (:func:`check_fit`: the observation it was trained on, one action per
arm joint, a joint-rate bound within the arm's velocity limits).

Only the actor's mean is kept: deployment acts with the mean action (paper 000), so the
Gaussian's log-std and the critic stay in the training checkpoints. ``PolicyGuidance`` wraps a
loaded policy into the same ``NavState -> joint rates`` callable as the classical baseline, so the
in-process runner, the Gymnasium env and the guidance node all feed it the one observation of
:func:`~drl_guidance.core.observation.build_observation`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.core.dataclass_io import check_expansion
from torch import nn

from .observation import build_observation, observation_layout, observation_size

FORMAT = 'spacegnc-policy/1'
ACTIVATIONS = {'tanh': nn.Tanh, 'relu': nn.ReLU}

#: The PPO policy shipped with the package (``guidance: ppo``).
SHIPPED_POLICY = Path(__file__).resolve().parents[1] / 'policies' / 'motion_sync_ppo.pt'


class ActorNetwork(nn.Module):
    """The policy mean: an MLP from the (33,) observation to the (7,) action in [-1, 1] units.

    Layer names follow Stable-Baselines3's ``ActorCriticPolicy`` (``mlp_extractor.policy_net``
    then ``action_net``) so a trained SB3 policy's weights load without renaming.
    """

    def __init__(self, observation_size: int, action_size: int, hidden: list[int],
                 activation: str = 'tanh') -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width = observation_size
        for size in hidden:
            layers += [nn.Linear(width, size), ACTIVATIONS[activation]()]
            width = size
        self.policy_net = nn.Sequential(*layers)
        self.action_net = nn.Linear(width, action_size)

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        return self.action_net(self.policy_net(observation))


@dataclass(frozen=True)
class Policy:
    """A loaded policy: the actor in eval mode and the file's metadata."""

    actor: ActorNetwork
    meta: dict[str, Any]
    path: Path

    @property
    def max_joint_rate(self) -> float:
        return float(self.meta['max_joint_rate'])

    @property
    def failure_context(self) -> bool:
        """Trained on the observation with the failed-joint one-hot (paper 002 future work)."""
        return self.meta['observation_size'] == observation_size(True)

    def act(self, observation: NDArray[np.float32]) -> NDArray[np.float64]:
        """The mean action, clipped to [-1, 1]."""
        with torch.no_grad():
            mean = self.actor(torch.as_tensor(observation, dtype=torch.float32)[None])[0]
        return np.clip(mean.numpy().astype(np.float64), -1.0, 1.0)


def policy_digest(meta: dict[str, Any], actor_state: dict[str, torch.Tensor]) -> str:
    """``sha256:<hex>`` of the format, ``meta`` (less its ``digest``) and the actor's tensors."""
    sha = hashlib.sha256(FORMAT.encode() + b'\n')
    rest = {key: value for key, value in meta.items() if key != 'digest'}
    sha.update(json.dumps(rest, sort_keys=True, separators=(',', ':'), default=repr).encode())
    for name in sorted(actor_state):
        tensor = actor_state[name].detach().cpu().contiguous()
        sha.update(f'\n{name} {tensor.dtype} {list(tensor.shape)}\n'.encode())
        sha.update(tensor.reshape(-1).view(torch.uint8).numpy().tobytes())
    return f'sha256:{sha.hexdigest()}'


def save_policy(path: Path, actor_state: dict[str, torch.Tensor], meta: dict[str, Any]) -> Path:
    """Write a policy file (weights, plain metadata and their digest); checked by loading it
    back."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {key: value.detach().cpu().clone() for key, value in actor_state.items()}
    meta = {key: value for key, value in meta.items() if key != 'digest'}
    meta['digest'] = policy_digest(meta, state)
    tmp = path.with_suffix(path.suffix + '.tmp')
    torch.save({'format': FORMAT, 'meta': meta, 'actor': state}, tmp)
    tmp.replace(path)
    load_policy(path)
    return path


def load_policy(path: str | Path) -> Policy:
    """Read and check a policy file; a bad one raises one ValueError naming what is wrong.

    Read once per file version: campaigns build a guidance per episode, and ``select_guidance``
    checks the file before the node or the campaign builds from it.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f'policy_file {path}: no such file')
    stat = path.stat()
    return _read_policy(path, stat.st_ino, stat.st_mtime_ns, stat.st_size)


#: The widest hidden layer a policy file may ask for (the shipped one is 300 wide).
MAX_HIDDEN = 4096


@functools.lru_cache(maxsize=8)
def _read_policy(path: Path, _inode: int, _mtime_ns: int, _size: int) -> Policy:
    """``load_policy`` of one version of the file (the stat fields are the cache key)."""
    where = f'policy_file {path}'
    try:
        data = torch.load(path, map_location='cpu', weights_only=True)
    except Exception as exc:   # torch raises many kinds (pickle, zip, unsafe global)
        raise ValueError(f'{where}: not a weights-only torch file ({type(exc).__name__}: '
                         f'{str(exc).splitlines()[0] if str(exc) else ""})') from None
    if not isinstance(data, dict) or data.get('format') != FORMAT:
        raise ValueError(f'{where}: format is not {FORMAT!r}')
    meta, state = data.get('meta'), data.get('actor')
    if not isinstance(meta, dict) or not isinstance(state, dict) or not all(
            isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in state.items()):
        raise ValueError(f"{where}: needs a 'meta' dict and an 'actor' dict of tensors")
    if 'digest' not in meta:
        raise ValueError(f'{where}: meta.digest is missing (a file from before policy files '
                         'carried their digest, or not written by save_policy)')
    # A pickle keeps shared objects shared: a few bytes can hold lists nested 10^9 values deep,
    # which the digest's JSON would write out in full. Metadata is a few dozen values.
    check_expansion(meta, f'{where}: meta', limit=100_000)
    try:
        digest = policy_digest(meta, state)
    except Exception as exc:    # metadata that is not plain data, a tensor of no byte view
        raise ValueError(f'{where}: cannot compute the digest ({type(exc).__name__}: {exc})'
                         ) from None
    if meta['digest'] != digest:
        raise ValueError(f'{where}: meta.digest does not match the weights and metadata '
                         '(the file is damaged or was edited)')
    for key in ('observation_size', 'action_size', 'hidden', 'activation', 'max_joint_rate'):
        if key not in meta:
            raise ValueError(f'{where}: meta.{key} is missing')
    try:
        _check_meta(where, meta)
    except (TypeError, RuntimeError) as exc:    # a list where a name goes, a tensor of many
        raise ValueError(f'{where}: meta holds a value of the wrong kind ({exc})') from None
    hidden = [int(h) for h in meta['hidden']]
    expected = _actor_shapes(int(meta['observation_size']), int(meta['action_size']), hidden)
    shapes = {key: tuple(value.shape) for key, value in state.items()}
    if shapes != expected:
        wrong = sorted(set(shapes) ^ set(expected)) or sorted(
            key for key in shapes if shapes[key] != expected[key])
        raise ValueError(f'{where}: actor weights do not fit meta.hidden {meta["hidden"]} and '
                         f'meta.action_size {meta["action_size"]} (first misfit: {wrong[0]})')
    if not all(torch.isfinite(t).all() for t in state.values()):
        raise ValueError(f'{where}: actor weights hold NaN or Inf')
    actor = ActorNetwork(int(meta['observation_size']), int(meta['action_size']), hidden,
                         meta['activation'])
    try:
        actor.load_state_dict(state)
    except RuntimeError as exc:
        raise ValueError(f'{where}: actor weights do not fit meta.hidden '
                         f'{meta["hidden"]}: {str(exc).splitlines()[0]}') from None
    return Policy(actor.eval(), meta, path)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _check_meta(where: str, meta: dict[str, Any]) -> None:
    """The metadata's own sense: types, ranges, this guidance's observation."""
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
    if meta['activation'] not in ACTIVATIONS:
        raise ValueError(f'{where}: meta.activation {meta["activation"]!r} is not one of '
                         f'{sorted(ACTIVATIONS)}')
    rate = meta['max_joint_rate']
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not (
            math.isfinite(rate) and rate > 0.0):
        raise ValueError(f'{where}: meta.max_joint_rate must be a finite number > 0, got '
                         f'{rate!r}')


def _actor_shapes(observation_size: int, action_size: int,
                  hidden: list[int]) -> dict[str, tuple[int, ...]]:
    """The tensor shapes of ``ActorNetwork(observation_size, action_size, hidden)``."""
    shapes, width = {}, observation_size
    for i, size in enumerate(hidden):
        shapes[f'policy_net.{2 * i}.weight'] = (size, width)
        shapes[f'policy_net.{2 * i}.bias'] = (size,)
        width = size
    shapes['action_net.weight'] = (action_size, width)
    shapes['action_net.bias'] = (action_size,)
    return shapes


def check_fit(policy: Policy, model: ServicerConfig) -> ServicerModel:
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


def check_task(policy: Policy, task: str) -> None:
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
    """

    def __init__(self, policy: Policy, model: ServicerConfig) -> None:
        self.policy = policy
        self.servicer = check_fit(policy, model)
        n = self.servicer.layout.n_arm
        self.last_rates = np.zeros(n)
        # One 33 x 300 x 300 x 300 x 7 forward pass a step: extra threads only contend with
        # the simulation (measured 0.23 ms with one thread, 5.6 ms with two on a loaded machine).
        torch.set_num_threads(1)

    @property
    def uses_health(self) -> bool:
        """Whether it reads ``nav.failed_joints`` (the guidance node then joins the health)."""
        return self.policy.failure_context

    def __call__(self, nav: NavState) -> NDArray[np.float64]:
        rate = self.policy.max_joint_rate
        observation = build_observation(nav, self.servicer, self.last_rates,
                                        max_joint_rate=rate,
                                        failure_context=self.policy.failure_context)
        self.last_rates = self.policy.act(observation) * rate
        return self.last_rates.copy()
