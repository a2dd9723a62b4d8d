"""Set-point anti-windup of a guidance law (paper 001's unknown held target).

The controller integrates the guidance rates into its joint set-point. When the joints lag it
(a computed-torque controller whose model lacks a heavy held target has a fraction of the gain
it believes), the set-point runs ahead, its position error builds torque that overshoots, and
the pose loop oscillates. The anti-windup replays the controller's integration
(:class:`~episode_loop.core.rates.RateIntegrator` from ``arm_q0``) and subtracts
``k_leak (q_sp - q)`` from the law's rates, so the set-point stays near the measured joints.
It needs no model of the target.

It sits between a law and the controller, the same for every law: the classical baseline and a
learned policy alike (a policy cannot learn it: ``q_sp`` is not in paper 001's eq. (7)
observation, so it learns the law's own rates and is served with this correction around it, in
training as in deployment).
"""

from __future__ import annotations

import numpy as np
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.rates import RateIntegrator
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import finite_vector, require_positive

Vector = NDArray[np.float64]


def scale_to_limit(rates: Vector, limit: float) -> Vector:
    """``rates`` scaled down as a whole, direction kept, so that none exceeds ``limit``."""
    peak = float(np.max(np.abs(rates)))
    return rates * (limit / peak) if peak > limit else rates


class SetpointLeak:
    """The correction of the module docstring, one per episode (it keeps the set-point).

    :param gain: k_leak, 1/s.  :param arm_q0: (n,) the set-point the first segment starts
    from, rad.  :param period: guidance period, s.
    """

    def __init__(self, gain: float, arm_q0: ArrayLike, period: float) -> None:
        require_positive('setpoint_leak', gain)
        self.gain = float(gain)
        self._setpoint = RateIntegrator(finite_vector('guidance.arm_q0', arm_q0), period)

    @classmethod
    def of(cls, setup: GuidanceSetup) -> SetpointLeak | None:
        """The episode's anti-windup, ``None`` where its ``setpoint_leak`` is 0 (off)."""
        return (cls(setup.setpoint_leak, setup.arm_q0, setup.period)
                if setup.setpoint_leak > 0.0 else None)

    def correct(self, rates: Vector, joints: Vector) -> Vector:
        """``rates - k_leak (q_sp - q)`` (a new array)."""
        return rates - self.gain * (self._setpoint.position - joints)

    def advance(self, rates: Vector) -> None:
        """Take the rates commanded this period into the replayed set-point."""
        self._setpoint.segment(0.0, rates)

    def apply(self, rates: Vector, joints: Vector, limit: float) -> Vector:
        """The commanded rates for a law's ``rates``: corrected, scaled to ``limit``, taken."""
        commanded = scale_to_limit(self.correct(rates, joints), limit)
        self.advance(commanded)
        return commanded
