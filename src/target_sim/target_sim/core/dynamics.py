"""Torque-free tumbling target: Euler's equations on a one-body Pinocchio model.

Paper 002 eq. (2): ``I w_dot = (I w) x w`` with ``w`` the body-frame angular velocity and ``I``
the inertia about the centre of mass (``TargetGeometry.inertia``). Instead of integrating that
equation and a quaternion kinematics by hand, the target is a single free-flyer body in a
Pinocchio model with zero gravity; ``pin.aba`` with zero generalized force gives eq. (2) (and
a force-free centre of mass), and ``LieGroupRK4`` integrates it on SE(3), the same RKMK4
integrator the servicer uses, so both bodies see the same time discretisation.

Conventions (Pinocchio's free-flyer, as in ``space_manipulator_dynamics``):

* ``q = [p_w (3), quat (x, y, z, w)]``: world position of the centre of mass and attitude of the
  target frame ``t`` in the world frame, ``R = R_wt`` (``q`` is ``oMt`` as a 7-vector).
* ``v = [v_t (3), w_t (3)]``: the body-frame twist, linear velocity of the centre of mass and
  angular velocity, both in target axes. World values are ``R v_t`` and ``R w_t``.
* Angular momentum about the centre of mass ``h_w = R I w_t`` and rotational energy
  ``T = w_t . I w_t / 2`` are invariants of eq. (2): the tests measure their drift.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from space_manipulator_dynamics.core.integrator import LieGroupRK4
from spacegnc_util.core.validation import finite_vector, require, require_positive

from .geometry import TargetGeometry

Vector = NDArray[np.float64]

#: Tolerance on ``|quaternion| - 1`` accepted from a config.
QUATERNION_NORM_TOLERANCE = 1e-6


def _as_tuple(field_name: str, value: ArrayLike, size: int) -> tuple[float, ...]:
    return tuple(float(x) for x in finite_vector(field_name, value, size))


@dataclass(frozen=True)
class TargetConfig:
    """Initial state and geometry of the target.

    Vector fields accept any sequence and are stored as tuples of floats (hashable, and what a
    ROS ``double[]`` parameter gives).

    :param geometry: shape and mass properties.
    :param position: (3,) world position of the centre of mass at t = 0, m.
    :param quaternion: (4,) attitude ``R_wt`` at t = 0, (x, y, z, w), unit norm.
    :param angular_velocity: (3,) body-frame angular velocity at t = 0, rad/s (see
        ``spin_about_major_axis`` and ``tumble``).
    :param linear_velocity: (3,) world velocity of the centre of mass at t = 0, m/s.
    """

    geometry: TargetGeometry = field(default_factory=TargetGeometry)
    position: tuple[float, float, float] = (3.25, 0.0, 0.0)
    quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    linear_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        require(isinstance(self.geometry, TargetGeometry), 'target.geometry',
                f'must be a TargetGeometry, got {type(self.geometry).__name__}')
        # Frozen: normalise the stored vectors through object.__setattr__ once, here.
        for name, size in (('position', 3), ('quaternion', 4), ('angular_velocity', 3),
                           ('linear_velocity', 3)):
            object.__setattr__(self, name, _as_tuple(f'target.{name}', getattr(self, name), size))
        norm = float(np.linalg.norm(self.quaternion))
        require(abs(norm - 1.0) < QUATERNION_NORM_TOLERANCE, 'target.quaternion',
                f'must have unit norm (x, y, z, w), got norm {norm!r}')


def spin_about_major_axis(omega: float, geometry: TargetGeometry | None = None) -> Vector:
    """Body angular velocity ``omega * e_major`` (3,), rad/s: paper 000's spinning target.

    A spin about the major axis is a stable steady solution of eq. (2): the target keeps a
    constant body angular velocity and rotates about a fixed world axis.

    :param omega: spin rate, rad/s (paper 000: uniform in [-3, 3] deg/s).
    :param geometry: gives the major axis; x for every valid ``TargetGeometry``.
    """
    rate = float(finite_vector('omega', omega, 1)[0])
    axis = (geometry or TargetGeometry()).major_axis
    out = np.zeros(3)
    out[axis] = rate
    return out


def tumble(omega_vec: ArrayLike) -> Vector:
    """Body angular velocity for a general tumble (3,), rad/s, checked and returned as is.

    The counterpart of ``spin_about_major_axis`` for an arbitrary initial rate, e.g. paper 001
    section 4.2.3's residual spin with each component uniform in [-5, 5] deg/s. The motion is
    then a torque-free precession (Poinsot), not a steady spin.

    :param omega_vec: (3,) body-frame angular velocity, rad/s.
    """
    return finite_vector('omega_vec', omega_vec, 3).copy()


def build_target_model(geometry: TargetGeometry) -> pin.Model:
    """One free-flyer body with the target's mass and inertia at its origin, zero gravity."""
    model = pin.Model()
    model.name = 'target'
    joint_id = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), 'target')
    model.appendBodyToJoint(joint_id, pin.Inertia(geometry.mass, np.zeros(3), geometry.inertia),
                            pin.SE3.Identity())
    # Pinocchio defaults to 9.81 m/s^2 downwards; the target is in free fall in orbit.
    model.gravity = pin.Motion.Zero()
    return model


class TargetSim:
    """The tumbling target: state ``(q, v)`` advanced by ``step(dt)`` with RKMK4 + ABA."""

    def __init__(self, config: TargetConfig | None = None) -> None:
        """:param config: initial state and geometry; defaults to ``TargetConfig()``."""
        self.config = config if config is not None else TargetConfig()
        self.model = build_target_model(self.config.geometry)
        self.data = self.model.createData()
        self._integrator = LieGroupRK4(self.model)
        self._inertia = self.config.geometry.inertia
        self._tau = np.zeros(self.model.nv)
        self._t = 0.0
        self._t_carry = 0.0  # Kahan sum: 42 000 steps of 0.01 s end at 420 s, not 2e-10 s off
        self._q = np.concatenate((self.config.position, self.config.quaternion))
        rotation = pin.XYZQUATToSE3(self._q).rotation
        # The config gives the world linear velocity; the free-flyer state is body-frame.
        self._v = np.concatenate((rotation.T @ np.asarray(self.config.linear_velocity),
                                  self.config.angular_velocity))

    def _acceleration(self, q: Vector, v: Vector) -> Vector:
        # Zero generalized force: ABA's angular block is I^-1 ((I w) x w), eq. (2).
        return pin.aba(self.model, self.data, q, v, self._tau).copy()

    def step(self, dt: float) -> None:
        """Advance the state by ``dt`` seconds (> 0)."""
        require_positive('dt', dt)
        self._q, self._v = self._integrator.step(self._q, self._v, dt, self._acceleration)
        increment = dt - self._t_carry
        total = self._t + increment
        self._t_carry = (total - self._t) - increment
        self._t = total

    @property
    def t(self) -> float:
        """Simulated time since the initial state, s."""
        return self._t

    @property
    def q(self) -> Vector:
        """(7,) configuration ``[p_w, quat (x, y, z, w)]`` (a copy)."""
        return self._q.copy()

    @property
    def v(self) -> Vector:
        """(6,) body-frame twist ``[v_t, w_t]``, m/s and rad/s (a copy)."""
        return self._v.copy()

    @property
    def pose(self) -> pin.SE3:
        """World pose of the target frame ``oMt`` (origin at the centre of mass)."""
        return pin.XYZQUATToSE3(self._q)

    @property
    def angular_velocity_body(self) -> Vector:
        """(3,) angular velocity in target axes, rad/s."""
        return self._v[3:].copy()

    @property
    def angular_velocity_world(self) -> Vector:
        """(3,) angular velocity in world axes, rad/s."""
        return self.pose.rotation @ self._v[3:]

    @property
    def linear_velocity_world(self) -> Vector:
        """(3,) world velocity of the centre of mass, m/s."""
        return self.pose.rotation @ self._v[:3]

    def angular_momentum_world(self) -> Vector:
        """(3,) angular momentum about the centre of mass in world axes, ``R I w_t``, N m s."""
        return self.pose.rotation @ (self._inertia @ self._v[3:])

    def rotational_energy(self) -> float:
        """Rotational kinetic energy ``w_t . I w_t / 2``, J."""
        w = self._v[3:]
        return 0.5 * float(w @ self._inertia @ w)
