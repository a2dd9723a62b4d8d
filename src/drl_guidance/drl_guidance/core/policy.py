"""Learned guidance policies on disk and in the loop: the actor network, its file, its guidance.

A policy file is one ``torch.save`` of plain data, read back with ``weights_only=True`` (no
pickled code runs on load)::

    {'format': 'spacegnc-policy/1',
     'meta': {'observation_size': 33, 'action_size': 7, 'hidden': [300, 300, 300],
              'activation': 'tanh', 'max_joint_rate': 0.06, ...provenance...},
     'actor': {<state_dict of ActorNetwork>}}

Only the actor's mean is kept: deployment acts with the mean action (paper 000), so the
Gaussian's log-std and the critic stay in the training checkpoints. ``PolicyGuidance`` wraps a
loaded policy into the same ``NavState -> joint rates`` callable as the classical baseline, so the
in-process runner, the Gymnasium env and the guidance node all feed it the one observation of
:func:`~drl_guidance.core.observation.build_observation`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from torch import nn

from .observation import OBSERVATION_SIZE, build_observation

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

    def act(self, observation: NDArray[np.float32]) -> NDArray[np.float64]:
        """The mean action, clipped to [-1, 1]."""
        with torch.no_grad():
            mean = self.actor(torch.as_tensor(observation, dtype=torch.float32)[None])[0]
        return np.clip(mean.numpy().astype(np.float64), -1.0, 1.0)


def save_policy(path: Path, actor_state: dict[str, torch.Tensor], meta: dict[str, Any]) -> Path:
    """Write a policy file (weights and plain metadata only); checked by loading it back."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {key: value.detach().cpu().clone() for key, value in actor_state.items()}
    tmp = path.with_suffix(path.suffix + '.tmp')
    torch.save({'format': FORMAT, 'meta': dict(meta), 'actor': state}, tmp)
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
    if not isinstance(meta, dict) or not isinstance(state, dict):
        raise ValueError(f"{where}: needs a 'meta' dict and an 'actor' state dict")
    for key in ('observation_size', 'action_size', 'hidden', 'activation', 'max_joint_rate'):
        if key not in meta:
            raise ValueError(f'{where}: meta.{key} is missing')
    if meta['observation_size'] != OBSERVATION_SIZE:
        raise ValueError(f'{where}: meta.observation_size is {meta["observation_size"]}, '
                         f'this guidance builds {OBSERVATION_SIZE}')
    if meta['activation'] not in ACTIVATIONS:
        raise ValueError(f'{where}: meta.activation {meta["activation"]!r} is not one of '
                         f'{sorted(ACTIVATIONS)}')
    if not float(meta['max_joint_rate']) > 0.0:
        raise ValueError(f'{where}: meta.max_joint_rate must be > 0')
    actor = ActorNetwork(int(meta['observation_size']), int(meta['action_size']),
                         [int(h) for h in meta['hidden']], meta['activation'])
    try:
        actor.load_state_dict(state)
    except RuntimeError as exc:
        raise ValueError(f'{where}: actor weights do not fit meta.hidden '
                         f'{meta["hidden"]}: {str(exc).splitlines()[0]}') from None
    if not all(torch.isfinite(t).all() for t in state.values()):
        raise ValueError(f'{where}: actor weights hold NaN or Inf')
    return Policy(actor.eval(), meta, path)


class PolicyGuidance:
    """Callable ``NavState -> desired joint rates (n,)``, rad/s, acting with the mean action.

    Keeps the rates it commanded last (the observation's last block), so build one per episode.
    """

    def __init__(self, policy: Policy, model: ServicerConfig) -> None:
        self.policy = policy
        self.servicer = ServicerModel(model)
        n = self.servicer.layout.n_arm
        if policy.meta['action_size'] != n:
            raise ValueError(f'policy_file {policy.path}: meta.action_size is '
                             f'{policy.meta["action_size"]}, the arm has {n} joints')
        self.last_rates = np.zeros(n)
        # One 33 x 300 x 300 x 300 x 7 forward pass a step: extra threads only contend with
        # the simulation (measured 0.23 ms with one thread, 5.6 ms with two on a loaded machine).
        torch.set_num_threads(1)

    def __call__(self, nav: NavState) -> NDArray[np.float64]:
        rate = self.policy.max_joint_rate
        observation = build_observation(nav, self.servicer, self.last_rates,
                                        max_joint_rate=rate)
        self.last_rates = self.policy.act(observation) * rate
        return self.last_rates.copy()
