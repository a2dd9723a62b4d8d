"""A collision shield around the learned actors (not in the paper).

Most of the MAPPO agents' failures under Table X are the last few centimetres of an inter-agent
encounter the actor misjudges (with perfect links too). As a flight system would put a simple,
checkable safety layer under a learned guidance, the shield adds to an actor's force command a
push straight away from the nearest heard neighbour while the two are closing inside
``radius``: zero at ``radius``, ``gain`` (in units of the thrust limit) at the collision distance,
linear between; the result is clipped to the thrust limits and the torque is left alone. It
acts on the observation only (entries 6-9, :mod:`.observation`), so training, evaluation and
the guidance node apply the same function.

Radius and gain were chosen on 4 000 episodes of seeds 10^6.. (not a campaign's) among 0.25-0.4 m
and 0.5-2: 0.35 m and 0.5 (larger gains push chasers into the target).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from .observation import OBS_SCALE


@dataclass(frozen=True)
class Shield:
    """:param radius: m, where the push starts; :param collision: m, where it is ``gain``
    (the evaluation's inter-agent collision distance); :param gain: of the thrust limit."""

    radius: float = 0.35
    collision: float = 0.15
    gain: float = 0.5

    def __call__(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Normalised actions ``(..., 3)`` for observations ``(..., 10)``."""
        rel = obs[..., 6:8] / OBS_SCALE[6]
        rel_v = obs[..., 8:10] / OBS_SCALE[8]
        distance = torch.linalg.vector_norm(rel, dim=-1, keepdim=True).clamp_min(1e-9)
        closing = (rel * rel_v).sum(-1, keepdim=True) < 0
        weight = ((self.radius - distance) / (self.radius - self.collision)).clamp(0.0, 1.0)
        push = -rel / distance * (self.gain * weight * closing)
        return torch.cat(((action[..., :2] + push).clamp(-1.0, 1.0), action[..., 2:]), -1)
