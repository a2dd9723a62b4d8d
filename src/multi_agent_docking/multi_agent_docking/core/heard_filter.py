"""What a chaser makes of what it hears: a Kalman filter per link (not in the paper).

The paper's agents observe the other chasers' states as received: at Table XI's 0.2 m of
position noise a policy trained on the truth dodges phantoms, into the target. A flight
navigation system would filter: each receiver runs, per sender and per axis, a constant-velocity
Kalman filter on the received position and velocity, its measurement noise the link's
specification (:class:`.comm.CommConfig`: white noise plus quantisation, sigma^2 + q^2 / 12),
its process noise the sender's largest acceleration as white acceleration (the thrust limit over
the lightest mass of Table IV); the estimate is then predicted over the link delay. The
velocity is received 40 times more precisely than the position (0.005 m/s against 0.2 m per
second of flight), so the filter carries the position by the velocity: at 0.2 m it holds the
position to about 3 cm.

The filter's covariance does not depend on the data, so one 2 x 2 recursion serves every link
of every episode. Perfect links (no noise) pass through unchanged; the bias random walk, common
to a link, is not observable and stays.
"""

from __future__ import annotations

import numpy as np
import torch

from .comm import CommConfig
from .config import TaskConfig


class HeardFilter:
    """Filters ``(E, N, N, 2)`` heard positions and velocities, one control step per call.

    Element-wise arithmetic with the gains of the shared recursion, so an entry's estimate is
    the same in any batch (the guidance node filters one chaser's links alone).
    """

    def __init__(self, comm: CommConfig, task: TaskConfig) -> None:
        t = self._period = task.period
        accel = task.max_force / (task.mass - task.mass_range)
        self._active = comm.position_sigma > 0 or comm.velocity_sigma > 0
        self._transition = np.array(((1.0, t), (0.0, 1.0)))
        self._process = accel ** 2 * np.array(((t ** 4 / 4, t ** 3 / 2), (t ** 3 / 2, t ** 2)))
        self._measurement = np.diag((
            comm.position_sigma ** 2 + comm.position_quantization ** 2 / 12,
            comm.velocity_sigma ** 2 + comm.velocity_quantization ** 2 / 12))
        self._delay = comm.delay
        self._covariance = self._measurement
        self._position: torch.Tensor | None = None
        self._velocity: torch.Tensor | None = None

    def __call__(self, position: torch.Tensor, velocity: torch.Tensor
                 ) -> tuple[torch.Tensor, torch.Tensor]:
        if not self._active:
            return position, velocity
        if self._position is None:
            self._position, self._velocity = position, velocity
        else:
            f = self._transition
            p = f @ self._covariance @ f.T + self._process
            gain = p @ np.linalg.inv(p + self._measurement)
            self._covariance = (np.eye(2) - gain) @ p
            predicted = self._position + self._period * self._velocity
            dp, dv = position - predicted, velocity - self._velocity
            (k_pp, k_pv), (k_vp, k_vv) = gain.tolist()
            self._position = predicted + k_pp * dp + k_pv * dv
            self._velocity = self._velocity + k_vp * dp + k_vv * dv
        return self._position + self._delay * self._velocity, self._velocity
