"""Computed-torque control, paper 001 eq. (12) / paper 002 eq. (3).

    tau = H(q) (qdd* + K_d (qd* - qd) + K_p e) + C(q, qd) qd

over all generalized coordinates, base and arm together, so the base thrusters and reaction
wheels cancel the arm's reaction on the base. ``H`` and ``C`` are those of the controller's own
model (which may not know the payload: the "unknown target" case of paper 001). With zero
gravity, ``H a + C qd`` is exactly Pinocchio's RNEA at acceleration ``a``: one O(n) pass instead
of forming H and C (tests check RNEA = H a + C v).

Errors: arm ``e = q* - q`` (rad); base position ``R_b^T (r* - r)`` and attitude
``log3(R_b^T R*)``, both in the base frame like the base twist they drive. Saturation clips each
axis of the base force and torque and each joint torque to its limit (after the law, so it is a
real actuator limit: the loop is then no longer exactly linearised).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.core.validation import require, require_positive

from .setpoint import BaseReference, JointSegment

Vector = NDArray[np.float64]
#: ``(r* (3,), R* (3, 3), v_b* (6,), a_b* (6,))``, see ``BaseReference.at``.
BaseSetpoint = tuple[Vector, NDArray[np.float64], Vector, Vector]
#: ``(q* (n,), qd* (n,), qdd* (n,))``, see ``JointSegment.at``.
ArmSetpoint = tuple[Vector, Vector, Vector]


@dataclass(frozen=True)
class CtcConfig:
    """Gains (paper 001 Table 1), saturation, and the controller's model.

    :param base_kp: base PD stiffness, 1/s^2.  :param base_kd: base PD damping, 1/s.
    :param arm_kp: arm PD stiffness, 1/s^2.  :param arm_kd: arm PD damping, 1/s.
    :param max_base_force: per-axis thrust limit, N.
    :param max_base_torque: per-axis torque limit, N m.
    :param max_joint_torque: per-joint limit, N m (never above the URDF effort limit).
    :param model: the servicer model the controller believes in.
    """

    base_kp: float = 0.4
    base_kd: float = 0.3
    arm_kp: float = 2.5
    arm_kd: float = 1.25
    max_base_force: float = 100.0
    max_base_torque: float = 50.0
    max_joint_torque: float = 40.0
    model: ServicerConfig = field(default_factory=ServicerConfig)

    def __post_init__(self) -> None:
        for name in ('base_kp', 'base_kd', 'arm_kp', 'arm_kd', 'max_base_force',
                     'max_base_torque', 'max_joint_torque'):
            require_positive(f'ctc.{name}', getattr(self, name))
        require(self.model.payload.kind != 'spherical', 'ctc.model.payload.kind',
                'the controller cannot model a passive ball joint (use none or rigid)')


@dataclass(frozen=True)
class ControllerSetup:
    """What ``ctc_controller`` needs for one episode.

    :param config: gains, limits, the controller's model.
    :param base_position: (3,) base station, world, m.
    :param base_quaternion: (4,) base attitude at t = 0, (x, y, z, w).
    :param base_omega_world: (3,) base spin, world, rad/s (synchronised with the target).
    :param arm_q0: (n,) arm set-point held until guidance speaks, rad.
    :param rate_hz: control rate, Hz.
    :param setpoint_period: guidance sends a new arm set-point segment every this many s.
    """

    config: CtcConfig = field(default_factory=CtcConfig)
    base_position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    base_omega_world: tuple[float, float, float] = (0.0, 0.0, 0.0)
    arm_q0: tuple[float, ...] = ()
    rate_hz: float = 100.0
    setpoint_period: float = 0.3

    def __post_init__(self) -> None:
        require_positive('rate_hz', self.rate_hz)
        require_positive('setpoint_period', self.setpoint_period)

    def base_reference(self) -> BaseReference:
        return BaseReference(np.array(self.base_position), np.array(self.base_quaternion),
                             np.array(self.base_omega_world))

    def initial_segment(self) -> JointSegment:
        return JointSegment.hold(0.0, np.array(self.arm_q0, dtype=float))


class Efforts(NamedTuple):
    """Controller output."""

    base_wrench: Vector    # (6,) [force, torque], base frame, N / N m
    joint_torque: Vector   # (n,) N m


class ComputedTorqueController:
    """Eq. (12) on the controller's own model; one ``data``, reused every tick."""

    def __init__(self, config: CtcConfig | None = None) -> None:
        self.config = cfg = config or CtcConfig()
        self.servicer = ServicerModel(cfg.model)
        n = self.servicer.layout.n_arm
        self._kp = np.concatenate((np.full(6, cfg.base_kp), np.full(n, cfg.arm_kp)))
        self._kd = np.concatenate((np.full(6, cfg.base_kd), np.full(n, cfg.arm_kd)))
        self._limit = np.concatenate((
            np.full(3, cfg.max_base_force), np.full(3, cfg.max_base_torque),
            np.minimum(cfg.max_joint_torque, self.servicer.effort_limits)))
        self._lower = -self._limit
        nv = self.servicer.nv
        # Work arrays of compute(): rewritten every call, never handed out (RNEA copies its
        # input; the torque it returns is the call's own array).
        self._error = np.empty(nv)
        self._a_cmd = np.empty(nv)
        self._a_ref = np.empty(nv)

    def tracking_error(self, q: Vector, base_ref: BaseSetpoint, arm_ref: ArmSetpoint) -> Vector:
        """``e`` (nv,): base position and attitude errors in the base frame, then joints."""
        return self._tracking_error(q, base_ref, arm_ref, np.empty(self.servicer.nv))

    @staticmethod
    def _tracking_error(q: Vector, base_ref: BaseSetpoint, arm_ref: ArmSetpoint,
                        out: Vector) -> Vector:
        # ``.dot`` rather than ``@``: the same product, half the call cost on 3 x 3 operands;
        # XYZQUATToSE3 builds R_b as Quaternion(q[3:7]).toRotationMatrix() does, in one call.
        rotation_t = pin.XYZQUATToSE3(q[:7]).rotation.T
        out[:3] = rotation_t.dot(base_ref[0] - q[:3])
        out[3:6] = pin.log3(rotation_t.dot(base_ref[1]))
        np.subtract(arm_ref[0], q[7:], out=out[6:])
        return out

    def compute(self, q: Vector, v: Vector, base_ref: BaseSetpoint,
                arm_ref: ArmSetpoint) -> Efforts:
        """Efforts for state ``(q, v)`` (controller-model sizes) tracking the set-points.

        :param base_ref: ``(r*, R*, v_b*, a_b*)`` as from :meth:`BaseReference.at`.
        :param arm_ref: ``(q*, qd*, qdd*)`` as from :meth:`JointSegment.at`.
        """
        # a_cmd = a* + K_d (v* - v) + K_p e, on the work arrays: every call on a 13-vector
        # costs ~0.3 us against ~10 ns of arithmetic, so as few calls as the formula allows.
        a_cmd, a_ref = self._a_cmd, self._a_ref
        a_cmd[:6] = base_ref[2]
        a_cmd[6:] = arm_ref[1]
        a_cmd -= v
        a_cmd *= self._kd
        a_ref[:6] = base_ref[3]
        a_ref[6:] = arm_ref[2]
        a_cmd += a_ref
        kp_e = self._tracking_error(q, base_ref, arm_ref, self._error)
        kp_e *= self._kp
        a_cmd += kp_e
        tau = self.servicer.inverse_dynamics(q, v, a_cmd)
        # clip() without its Python wrapper (~1 us): the same limits, the same result
        np.minimum(tau, self._limit, out=tau)
        np.maximum(tau, self._lower, out=tau)
        return Efforts(tau[:6], tau[6:])
