"""The paper's LQR baseline: discrete-time, on the planar double integrator, collision-agnostic.

Per agent, the error state relative to its port ``x = (x, y, x_dot, y_dot, theta, theta_dot)``
(chaser minus port; ``theta`` minus the target's) and input ``u = (f_x, f_y, tau)``, ZOH over
the 1 s control period for the nominal mass 1 kg (``J = m side^2 / 6``); cost
``sum x^T Q x + u^T R u`` with the paper's ``Q = diag(10, 1, 200, 20, 2, 0.1)`` and
``R = diag(60000, 100000, 1000)``. The command is ``u = -K x`` clipped to Table III's limits.

The controller reads its error state from the agent's own observation (:mod:`.observation`):
it needs nothing of the other agents, which is why it collides.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import torch
from numpy.typing import NDArray

from .config import TaskConfig
from .observation import OBS_SCALE

Q_LQR = (10.0, 1.0, 200.0, 20.0, 2.0, 0.1)
R_LQR = (60000.0, 100000.0, 1000.0)


def plant_matrices(task: TaskConfig) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """ZOH ``A (6, 6)``, ``B (6, 3)`` of one chaser at nominal mass, state order of the module."""
    t = task.period
    inertia = task.mass * task.side ** 2 / 6.0
    a = np.eye(6)
    b = np.zeros((6, 3))
    for pos, vel, inp, gain in ((0, 2, 0, 1 / task.mass), (1, 3, 1, 1 / task.mass),
                                (4, 5, 2, 1 / inertia)):
        a[pos, vel] = t
        b[pos, inp] = 0.5 * t * t * gain
        b[vel, inp] = t * gain
    return a, b


def lqr_gain(task: TaskConfig, q: tuple[float, ...] = Q_LQR,
             r: tuple[float, ...] = R_LQR) -> NDArray[np.float64]:
    """``K (3, 6)`` from the discrete algebraic Riccati equation."""
    a, b = plant_matrices(task)
    qm, rm = np.diag(q), np.diag(r)
    p = scipy.linalg.solve_discrete_are(a, b, qm, rm)
    return np.linalg.solve(rm + b.T @ p @ b, b.T @ p @ a)


class LqrController:
    """Observations ``(B, N, 10)`` -> normalised actions ``(B, N, 3)`` in [-1, 1]."""

    def __init__(self, task: TaskConfig) -> None:
        self.gain = torch.from_numpy(lqr_gain(task))
        self._limits = torch.tensor((task.max_force, task.max_force, task.max_torque))
        self._scale = torch.tensor(OBS_SCALE[:6])

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        own = obs[..., :6].double() / self._scale
        # observation: (port - agent, port velocity - agent velocity, theta_t - theta, rate);
        # error state: agent - port, angle error theta - theta_t, rate.
        error = torch.cat((-own[..., :5], own[..., 5:]), -1)
        command = -(error @ self.gain.T)
        return (command / self._limits).clamp(-1.0, 1.0).to(obs.dtype)
