"""From desired joint rates, issued every guidance period, to controller set-point segments.

Rate ``w_k`` issued at ``t_k`` is reached at ``t_k + T`` by a constant acceleration
``(w_k - w_{k-1}) / T``, and the position integrates that ramp; so the set-point is continuous in
position and rate, with a piecewise-constant acceleration (the papers integrate the agent's rates
to the controller's position and acceleration set-points; this is the smooth way to do it).
"""

from __future__ import annotations

import numpy as np
from ctc_controller.core.setpoint import JointSegment
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import finite_vector, require_positive

Vector = NDArray[np.float64]


class RateIntegrator:
    """Stateful integrator of guidance rates into :class:`JointSegment` set-points."""

    def __init__(self, q0: ArrayLike, period: float) -> None:
        require_positive('guidance.period', period)
        self._q = finite_vector('rate_integrator.q0', q0).copy()
        self._rate = np.zeros_like(self._q)
        self._period = float(period)

    @property
    def position(self) -> Vector:
        """The position the next segment starts from, rad."""
        return self._q.copy()

    @property
    def rate(self) -> Vector:
        """The rate the current segment ends at, rad/s."""
        return self._rate.copy()

    def segment(self, t0: float, rate: ArrayLike) -> JointSegment:
        """The segment from ``t0`` that ramps to ``rate`` over one period; advances the state."""
        rate = finite_vector('guidance.rate', rate, self._q.size)
        period = self._period
        accel = (rate - self._rate) / period
        segment = JointSegment(t0, self._q.copy(), self._rate.copy(), accel)
        self._q = self._q + period * (self._rate + 0.5 * period * accel)
        self._rate = rate
        return segment
