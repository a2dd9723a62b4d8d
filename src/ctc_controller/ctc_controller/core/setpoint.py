"""Set-points consumed by the controller: an arm polynomial segment and a base reference.

Guidance publishes the arm set-point as a segment (``trajectory_msgs/JointTrajectory`` with
positions, velocities and accelerations at the segment start); the controller evaluates it at
every tick, so a 0.3 s guidance step and a 100 Hz controller agree on one smooth reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import finite_vector, require

Vector = NDArray[np.float64]
_ZERO6 = np.zeros(6)
_ZERO6.flags.writeable = False


@dataclass(frozen=True)
class JointSegment:
    """Constant-acceleration joint reference from ``t0``: ``q*(t) = q + qd tau + qdd tau^2 / 2``.

    :param t0: segment start, s (sim time).
    :param positions: (n,) rad.
    :param velocities: (n,) rad/s.
    :param accelerations: (n,) rad/s^2.
    """

    t0: float
    positions: Vector
    velocities: Vector
    accelerations: Vector
    #: ``[q*, qd*](tau) = (1, tau, tau^2 / 2) . _coefficients``, (3, 2n)
    _coefficients: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = np.asarray(self.positions).size
        object.__setattr__(self, 'positions', finite_vector('setpoint.positions', self.positions))
        object.__setattr__(self, 'velocities',
                           finite_vector('setpoint.velocities', self.velocities, n))
        object.__setattr__(self, 'accelerations',
                           finite_vector('setpoint.accelerations', self.accelerations, n))
        require(bool(np.isfinite(self.t0)), 'setpoint.t0', 'must be finite')
        coefficients = np.zeros((3, 2 * n))
        coefficients[0, :n], coefficients[0, n:] = self.positions, self.velocities
        coefficients[1, :n], coefficients[1, n:] = self.velocities, self.accelerations
        coefficients[2, :n] = self.accelerations
        object.__setattr__(self, '_coefficients', coefficients)

    @classmethod
    def hold(cls, t0: float, positions: ArrayLike) -> JointSegment:
        """Stay at ``positions``."""
        zero = np.zeros(np.asarray(positions).size)
        return cls(t0, np.asarray(positions, dtype=float), zero, zero)

    def at(self, t: float) -> tuple[Vector, Vector, Vector]:
        """``(q*, qd*, qdd*)`` at time ``t`` (``q*`` and ``qd*`` are views of one fresh array;
        ``qdd*`` is the segment's own, read it only)."""
        tau = t - self.t0
        # q + qd tau + qdd tau^2 / 2 and qd + qdd tau in one product (every tick: ~0.9 us
        # against ~2 us for six operations on n-vectors)
        both = np.array((1.0, tau, 0.5 * tau * tau)).dot(self._coefficients)
        n = self.positions.size
        return both[:n], both[n:], self.accelerations


@dataclass(frozen=True)
class BaseReference:
    """Base set-point: hold a position while spinning at a constant world rate.

    ``omega_world = 0`` holds the attitude; ``omega_world = w_trg e_x`` keeps the base
    synchronised with a target spinning about the same axis (paper 000). With the position held,
    the body-frame twist is ``[0, R^T w]``, constant for a constant-axis spin, so its
    acceleration is zero.

    :param position: (3,) world, m.  :param quaternion: (4,) ``(x, y, z, w)`` at ``t0``.
    :param omega_world: (3,) rad/s.  :param t0: s.
    """

    position: Vector
    quaternion: Vector
    omega_world: Vector
    t0: float = 0.0
    _rotation0: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _twist: Vector = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        position = finite_vector('base_ref.position', self.position, 3)
        position.flags.writeable = False     # returned by at(): callers must not mutate it
        object.__setattr__(self, 'position', position)
        quat = finite_vector('base_ref.quaternion', self.quaternion, 4)
        require(float(np.linalg.norm(quat)) > 1e-9, 'base_ref.quaternion', 'must not be zero')
        object.__setattr__(self, 'quaternion', quat / np.linalg.norm(quat))
        object.__setattr__(self, 'omega_world',
                           finite_vector('base_ref.omega_world', self.omega_world, 3))
        rotation0 = pin.Quaternion(self.quaternion).toRotationMatrix()
        object.__setattr__(self, '_rotation0', rotation0)
        # R(t) = exp(w t) R0 leaves w fixed, so the body rate R(t)^T w = R0^T w is constant.
        twist = np.concatenate((np.zeros(3), rotation0.T @ self.omega_world))
        twist.flags.writeable = False
        object.__setattr__(self, '_twist', twist)

    def at(self, t: float) -> tuple[Vector, NDArray[np.float64], Vector, Vector]:
        """``(r* (3,) world, R* (3, 3), v_b* (6,) body frame, a_b* (6,))`` at time ``t``."""
        rotation = pin.exp3(self.omega_world * (t - self.t0)).dot(self._rotation0)
        return self.position, rotation, self._twist, _ZERO6
