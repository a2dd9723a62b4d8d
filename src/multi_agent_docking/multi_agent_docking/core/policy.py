"""The deployed policy: one actor per chaser, weights only, deterministic.

Each actor is the MLP MAPPO trained for its agent (10 -> 256 -> 256 -> 6, tanh; Table VII): its
first 3 outputs are the pre-tanh location of the TanhNormal action distribution, the last 3
its scale (used in training only). At deployment the action is the distribution's centre
``tanh(loc)`` in [-1, 1]^3 (times Table III's limits: N, N, N m). A file holds one actor as
plain data (``torch.save``), loaded with ``weights_only=True`` (no pickled code runs)::

    {'format': 'spacegnc-docking-actor/1', 'digest': 'sha256:<hex>',
     'actor': {<state_dict of make_actor()>}}

``digest`` is the SHA-256 of the format and every tensor (name, dtype, shape, bytes), so a file
damaged on disk or in transit (a flipped weight loads without complaint from the zip) is
refused; the tensors must also be the actor's shapes, finite.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence
from pathlib import Path

import torch
from torch import nn

from .config import N_AGENTS
from .observation import OBS_SIZE
from .shield import Shield

HIDDEN = 256
ACTION_SIZE = 3
FORMAT = 'spacegnc-docking-actor/1'


def make_actor() -> nn.Sequential:
    """The actor network (untrained)."""
    return nn.Sequential(nn.Linear(OBS_SIZE, HIDDEN), nn.Tanh(), nn.Linear(HIDDEN, HIDDEN),
                         nn.Tanh(), nn.Linear(HIDDEN, 2 * ACTION_SIZE))


def actor_digest(state: Mapping[str, torch.Tensor]) -> str:
    """``sha256:<hex>`` of the format and the tensors of ``state``."""
    sha = hashlib.sha256(FORMAT.encode())
    for name in sorted(state):
        tensor = state[name].detach().cpu().contiguous()
        sha.update(f'\n{name} {tensor.dtype} {list(tensor.shape)}\n'.encode())
        sha.update(tensor.reshape(-1).view(torch.uint8).numpy().tobytes())
    return f'sha256:{sha.hexdigest()}'


def save_actor(path: str | Path, actor: nn.Module) -> Path:
    """Write one actor file (weights and their digest), atomically; checked by loading it."""
    file = Path(path)
    state = {name: value.detach().cpu().clone() for name, value in actor.state_dict().items()}
    tmp = file.with_suffix(file.suffix + '.tmp')
    torch.save({'format': FORMAT, 'digest': actor_digest(state), 'actor': state}, tmp)
    tmp.replace(file)
    load_actor(file)
    return file


def load_actor(path: str | Path) -> nn.Sequential:
    """An actor from its weights file.

    :raises ValueError: naming the file and what is wrong (unreadable, not an actor file, a
        digest that does not match, missing/unexpected tensor, wrong shape, non-finite weight).
    """
    file = Path(path)
    try:
        data = torch.load(file, map_location='cpu', weights_only=True)
    except FileNotFoundError:
        raise ValueError(f'policy: {file}: no such file') from None
    except Exception as exc:    # torch raises pickle, zip and runtime errors for a bad file
        raise ValueError(f'policy: {file}: not a torch weights file ({exc})') from None
    if not isinstance(data, dict):
        raise ValueError(f'policy: {file}: expected an actor file, got {type(data).__name__}')
    if data.get('format') != FORMAT:
        raise ValueError(f'policy: {file}: format is not {FORMAT!r} (a bare state dict is a '
                         'file from before actor files carried their digest)')
    state = data.get('actor')
    if not isinstance(state, dict) or not all(
            isinstance(k, str) and isinstance(v, torch.Tensor) for k, v in state.items()):
        raise ValueError(f"policy: {file}: expected an 'actor' state dict of tensors")
    actor = make_actor()
    expected = actor.state_dict()
    for name in sorted(set(expected) | set(state)):
        if name not in state:
            raise ValueError(f'policy: {file}: missing tensor {name!r}')
        if name not in expected:
            raise ValueError(f'policy: {file}: unexpected tensor {name!r}')
        value = state[name]
        if value.shape != expected[name].shape:
            raise ValueError(f'policy: {file}: {name} has shape {tuple(value.shape)}, expected '
                             f'{tuple(expected[name].shape)}')
    if data.get('digest') != actor_digest(state):
        raise ValueError(f'policy: {file}: digest does not match the weights (the file is '
                         'damaged or was edited)')
    for name, value in state.items():
        if not torch.isfinite(value).all():
            raise ValueError(f'policy: {file}: {name} contains NaN or Inf')
    actor.load_state_dict(state)
    return actor.eval()


def act(actor: nn.Module, obs: torch.Tensor) -> torch.Tensor:
    """Deterministic normalised action ``(..., 3)`` of one actor for observations ``(..., 10)``."""
    with torch.no_grad():
        return torch.tanh(actor(obs.float())[..., :ACTION_SIZE])


class PolicyController:
    """The three actors as an evaluation controller: ``(E, N, 10)`` -> ``(E, N, 3)``, under
    ``shield`` when given (:mod:`.shield`)."""

    def __init__(self, actors: Sequence[nn.Module], shield: Shield | None = None) -> None:
        if len(actors) != N_AGENTS:
            raise ValueError(f'policy: expected {N_AGENTS} actors, got {len(actors)}')
        self.actors = tuple(actors)
        self.shield = shield

    @classmethod
    def from_files(cls, paths: Sequence[str | Path], shield: Shield | None = None
                   ) -> PolicyController:
        return cls([load_actor(p) for p in paths], shield)

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        action = torch.stack([act(actor, obs[..., i, :]) for i, actor in enumerate(self.actors)],
                             dim=-2).to(obs.dtype)
        return action if self.shield is None else self.shield(obs, action)
