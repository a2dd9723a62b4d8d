"""Learned guidance policies on disk and in the loop: the actor network, its file, its guidance.

A policy file is one ``torch.save`` of plain data, read back with ``weights_only=True`` (no
pickled code runs on load)::

    {'format': 'spacegnc-policy/1',
     'meta': {'observation_size': 33, 'action_size': 7, 'hidden': [300, 300, 300],
              'activation': 'tanh', 'max_joint_rate': 0.06, ['output': 'tanh',]
              ...provenance...,
              'digest': 'sha256:<hex>'},
     'actor': {<state_dict of ActorNetwork>}}

``meta.digest`` is the SHA-256 of the format, the rest of the metadata (canonical JSON) and every
actor tensor (name, dtype, shape, bytes): a file damaged on disk or in transit (bytes flipped in a
weight, the zip's entries do not check it) is refused at load, not flown. A digest is integrity,
not authorship: whoever can write a file can write its digest, so the loader also checks that
the policy fits the task (:func:`check_fit`: the observation it was trained on, one action per
arm joint, a joint-rate bound within the arm's velocity limits).

Only the actor's mean is kept: deployment acts with the mean action (paper 000), so the
Gaussian's log-std and the critic stay in the training checkpoints (``meta.output: tanh`` for
an actor imported from SAC or TD3, whose deterministic action is tanh of its last layer). The
metadata checks, the fit and ``PolicyGuidance`` are torch-free, in :mod:`.policy_check`, shared
with the ONNX runtime (:mod:`.onnx_policy`). ``PolicyGuidance`` wraps a loaded policy into the
same ``NavState -> joint rates`` callable as the classical baseline, so the in-process runner,
the Gymnasium env and the guidance node all feed it the one observation of
:func:`~drl_guidance.core.observation.build_observation`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray
from spacegnc_util.core.dataclass_io import check_expansion
from torch import nn

from .policy_check import (
    MAX_HIDDEN,
    SHIPPED_POLICIES,
    SHIPPED_POLICY,
    LoadedPolicy,
    PolicyGuidance,
    check_fit,
    check_meta,
    check_task,
    read_once_per_version,
)

__all__ = ['FORMAT', 'MAX_HIDDEN', 'SHIPPED_POLICIES', 'SHIPPED_POLICY', 'ActorNetwork', 'Policy',
           'PolicyGuidance', 'check_fit', 'check_task', 'load_policy', 'policy_digest',
           'save_policy']

FORMAT = 'spacegnc-policy/1'
ACTIVATIONS = {'tanh': nn.Tanh, 'relu': nn.ReLU}


class ActorNetwork(nn.Module):
    """The policy mean: an MLP from the (33,) observation to the (7,) action in [-1, 1] units.

    Layer names follow Stable-Baselines3's ``ActorCriticPolicy`` (``mlp_extractor.policy_net``
    then ``action_net``) so a trained SB3 policy's weights load without renaming.
    """

    def __init__(self, observation_size: int, action_size: int, hidden: list[int],
                 activation: str = 'tanh', output: str = 'linear') -> None:
        super().__init__()
        layers: list[nn.Module] = []
        width = observation_size
        for size in hidden:
            layers += [nn.Linear(width, size), ACTIVATIONS[activation]()]
            width = size
        self.policy_net = nn.Sequential(*layers)
        self.action_net = nn.Linear(width, action_size)
        # SAC's and TD3's deterministic actions are tanh of the last layer (``meta.output``);
        # PPO's is the layer itself. No weights, so the state_dict is the same either way.
        self.squash = nn.Tanh() if output == 'tanh' else nn.Identity()

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        return self.squash(self.action_net(self.policy_net(observation)))


@dataclass(frozen=True)
class Policy(LoadedPolicy):
    """A loaded policy file: the actor in eval mode and the file's metadata."""

    actor: ActorNetwork

    def mean(self, observation: NDArray[np.float32]) -> NDArray[np.float32]:
        with torch.no_grad():
            return self.actor(torch.as_tensor(observation, dtype=torch.float32)[None])[0].numpy()

    def single_threaded(self) -> None:
        """Act on one thread (torch's intra-op pool is process-wide)."""
        torch.set_num_threads(1)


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


@read_once_per_version
def load_policy(path: Path) -> Policy:
    """Read and check a policy file; a bad one raises one ValueError naming what is wrong.
    Read once per file version (:func:`.policy_check.read_once_per_version`)."""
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
    try:
        check_meta(where, meta)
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
                         meta['activation'], meta.get('output', 'linear'))
    try:
        actor.load_state_dict(state)
    except RuntimeError as exc:
        raise ValueError(f'{where}: actor weights do not fit meta.hidden '
                         f'{meta["hidden"]}: {str(exc).splitlines()[0]}') from None
    return Policy(meta=meta, path=path, actor=actor.eval())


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
