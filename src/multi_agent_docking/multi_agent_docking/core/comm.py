"""Inter-agent communication constraints of Table X, vectorised over episodes and links.

Every ordered pair (receiver ``i``, sender ``j != i``) is one link carrying the sender's
position and velocity ``x = (r, v)`` once per control step ``k``:

1. the sample is the sender's state ``delay`` s before the step, taken from a finite buffer of
   sub-step states (200 ms = 2 sub-steps of 0.1 s; while it fills, its oldest entry);
2. ``m_k = Q(x + b_k + sigma n_k)``, ``n_k ~ N(0, I)``, ``Q`` rounding to the quantisation
   (positions and velocities each their own sigma and resolution);
3. the bias walks: ``b_{k+1} = b_k + f sigma w_k``, ``w_k ~ N(0, I)`` ("bias drift fraction per
   step" ``f``: the step's standard deviation is ``f`` times the noise sigma), ``b_0 = 0``;
4. with probability ``dropout`` the message is lost and the receiver keeps the last one it got
   (never at k = 0).

The random numbers of an episode are drawn up front from its own generator
(:func:`draw_episode_noise`), the same count whatever the parameters, so an episode is the same
whichever batch it runs in and configurations compare on common random numbers.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import torch
from spacegnc_util.core.validation import require, require_non_negative

from .config import N_AGENTS

#: Links as (receiver, sender), in the order of the noise arrays.
LINKS = tuple((i, j) for i in range(N_AGENTS) for j in range(N_AGENTS) if i != j)


@dataclass(frozen=True)
class CommConfig:
    """Table X; the defaults are the paper's evaluation values (:data:`PERFECT`: none).

    :param position_sigma: m. :param velocity_sigma: m/s (1 sigma white noise).
    :param position_quantization: m. :param velocity_quantization: m/s (0: none).
    :param bias_drift_fraction: bias random-walk step per control step, in noise sigmas.
    :param delay: link delay, s (whole sub-steps). :param dropout: loss probability per step.
    """

    position_sigma: float = 0.02
    velocity_sigma: float = 0.005
    position_quantization: float = 0.01
    velocity_quantization: float = 0.001
    bias_drift_fraction: float = 0.02
    delay: float = 0.2
    dropout: float = 0.001

    def __post_init__(self) -> None:
        for name in ('position_sigma', 'velocity_sigma', 'position_quantization',
                     'velocity_quantization', 'bias_drift_fraction', 'delay'):
            require_non_negative(name, getattr(self, name))
        require(math.isfinite(self.dropout) and 0.0 <= self.dropout < 1.0, 'dropout',
                f'must be a probability in [0, 1), got {self.dropout!r}')

    def delay_substeps(self, dt: float) -> int:
        return round(self.delay / dt)


PERFECT = CommConfig(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class EpisodeNoise:
    """Pre-drawn randomness of ``E`` episodes of ``steps`` control steps.

    ``normal (E, steps, links, 8)``: 4 noise then 4 bias-step normals per link;
    ``uniform (E, steps, links)``: dropout draws; ``eps (E, steps, N, 4)``: observation eps.
    """

    normal: torch.Tensor
    uniform: torch.Tensor
    eps: torch.Tensor

    @staticmethod
    def stack(parts: list[EpisodeNoise]) -> EpisodeNoise:
        return EpisodeNoise(*(torch.cat([getattr(p, name) for p in parts])
                              for name in ('normal', 'uniform', 'eps')))


def draw_episode_noise(rng: np.random.Generator, steps: int) -> EpisodeNoise:
    """One episode's random numbers, in a fixed order (float64)."""
    normal = rng.standard_normal((1, steps, len(LINKS), 8))
    uniform = rng.random((1, steps, len(LINKS)))
    eps = rng.uniform(0.95, 1.05, (1, steps, N_AGENTS, 4))
    return EpisodeNoise(*(torch.from_numpy(a) for a in (normal, uniform, eps)))


class CommLink:
    """The links of ``E`` episodes: :meth:`push` every sub-step's states into the delay
    buffer, :meth:`receive` once per control step."""

    def __init__(self, cfg: CommConfig, episodes: int, dt: float,
                 dtype: torch.dtype = torch.float64) -> None:
        """:param dt: sub-step of the pushed states, s (sets the buffer length)."""
        self.cfg = cfg
        self._buffer: deque[torch.Tensor] = deque(maxlen=cfg.delay_substeps(dt) + 1)
        self._sigma = torch.tensor((cfg.position_sigma,) * 2 + (cfg.velocity_sigma,) * 2,
                                   dtype=dtype)
        self._quant = torch.tensor((cfg.position_quantization,) * 2
                                   + (cfg.velocity_quantization,) * 2, dtype=dtype)
        self._bias = torch.zeros(episodes, len(LINKS), 4, dtype=dtype)
        self._last: torch.Tensor | None = None
        self._receiver = torch.tensor([i for i, _ in LINKS])
        self._sender = torch.tensor([j for _, j in LINKS])

    def push(self, position: torch.Tensor, velocity: torch.Tensor) -> None:
        """The agents' true states ``(E, N, 2)`` of one sub-step (or of the start)."""
        self._buffer.append(torch.cat((position, velocity), -1))

    def receive(self, normal: torch.Tensor, uniform: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """What every receiver holds of every sender this control step.

        :param normal: ``(E, links, 8)``; :param uniform: ``(E, links)`` of this step.
        :returns: heard positions and velocities ``(E, N, N, 2)``, ``[e, i, j]`` = i's of j
            (the diagonal holds the agent's own true state).
        """
        sent = self._buffer[0]          # delay s old, or the oldest while the buffer fills
        x = sent[:, self._sender]
        m = x + self._bias + self._sigma * normal[..., :4]
        quant = self._quant > 0
        if quant.any():
            q = torch.where(quant, self._quant, 1.0)
            m = torch.where(quant, torch.round(m / q) * q, m)
        self._bias = self._bias + self.cfg.bias_drift_fraction * self._sigma * normal[..., 4:]
        if self._last is not None:
            m = torch.where((uniform < self.cfg.dropout)[..., None], self._last, m)
        self._last = m
        heard = sent[:, None].expand(-1, N_AGENTS, -1, -1).clone()
        heard[:, self._receiver, self._sender] = m
        return heard[..., :2], heard[..., 2:]
