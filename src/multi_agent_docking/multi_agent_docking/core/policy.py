"""The deployed policy: one actor per chaser, weights only, deterministic.

Each actor is the MLP MAPPO trained for its agent (10 -> 256 -> 256 -> 6, tanh; Table VII): its
first 3 outputs are the pre-tanh location of the TanhNormal action distribution, the last 3
its scale (used in training only). At deployment the action is the distribution's centre
``tanh(loc)`` in [-1, 1]^3 (times Table III's limits: N, N, N m). A file holds one actor's
``state_dict`` (``torch.save``), loaded with ``weights_only=True``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import torch
from torch import nn

from .config import N_AGENTS
from .observation import OBS_SIZE
from .shield import Shield

HIDDEN = 256
ACTION_SIZE = 3


def make_actor() -> nn.Sequential:
    """The actor network (untrained)."""
    return nn.Sequential(nn.Linear(OBS_SIZE, HIDDEN), nn.Tanh(), nn.Linear(HIDDEN, HIDDEN),
                         nn.Tanh(), nn.Linear(HIDDEN, 2 * ACTION_SIZE))


def load_actor(path: str | Path) -> nn.Sequential:
    """An actor from its weights file.

    :raises ValueError: naming the file and what is wrong (unreadable, not a state dict,
        missing/unexpected tensor, wrong shape, non-finite weight).
    """
    file = Path(path)
    try:
        state = torch.load(file, map_location='cpu', weights_only=True)
    except FileNotFoundError:
        raise ValueError(f'policy: {file}: no such file') from None
    except Exception as exc:    # torch raises pickle, zip and runtime errors for a bad file
        raise ValueError(f'policy: {file}: not a torch weights file ({exc})') from None
    actor = make_actor()
    expected = actor.state_dict()
    if not isinstance(state, dict):
        raise ValueError(f'policy: {file}: expected a state dict, got {type(state).__name__}')
    for name in sorted(set(expected) | set(state)):
        if name not in state:
            raise ValueError(f'policy: {file}: missing tensor {name!r}')
        if name not in expected:
            raise ValueError(f'policy: {file}: unexpected tensor {name!r}')
        value = state[name]
        if not isinstance(value, torch.Tensor) or value.shape != expected[name].shape:
            shape = tuple(value.shape) if isinstance(value, torch.Tensor) else type(value)
            raise ValueError(f'policy: {file}: {name} has shape {shape}, expected '
                             f'{tuple(expected[name].shape)}')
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
