"""Initial conditions of Table IV, drawn from a numpy generator (uniform on every range)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .config import N_AGENTS, START_POSITIONS, TaskConfig

Array = NDArray[np.float64]


@dataclass(frozen=True)
class InitialState:
    """``n`` episodes' initial states: positions/velocities ``(n, N, 2)`` (m, m/s), attitudes
    and rates ``(n, N)`` (rad, rad/s), masses ``(n, N)`` (kg), target spin ``(n,)`` (rad/s)."""

    position: Array
    velocity: Array
    theta: Array
    rate: Array
    mass: Array
    spin: Array

    def __len__(self) -> int:
        return len(self.spin)

    @staticmethod
    def concatenate(parts: list[InitialState]) -> InitialState:
        return InitialState(*(np.concatenate([getattr(p, name) for p in parts])
                              for name in ('position', 'velocity', 'theta', 'rate', 'mass',
                                           'spin')))


def sample_initial(task: TaskConfig, rng: np.random.Generator, n: int) -> InitialState:
    """``n`` draws of Table IV (fixed draw order, so a seed always gives the same episode)."""
    def uniform(half_width: float | Array, shape: tuple[int, ...]) -> Array:
        return rng.uniform(-1.0, 1.0, shape) * half_width

    start = np.asarray(START_POSITIONS)
    position = start + uniform(np.asarray(task.start_spread), (n, N_AGENTS, 2))
    velocity = uniform(task.speed_range, (n, N_AGENTS, 2))
    theta = uniform(math.radians(task.angle_range_deg), (n, N_AGENTS))
    rate = uniform(math.radians(task.rate_range_deg), (n, N_AGENTS))
    mass = task.mass + uniform(task.mass_range, (n, N_AGENTS))
    spin = np.radians(task.spin_deg + uniform(task.spin_range_deg, (n,)))
    return InitialState(position, velocity, theta, rate, mass, spin)
