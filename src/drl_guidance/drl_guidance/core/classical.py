"""Classical baseline guidance: damped-least-squares resolved-rate control (Wampler 1986).

Every guidance period the desired relative ee twist, in base axes, is a proportional law on the
pose error plus the goal's own motion relative to the base (feed-forward)::

    xi* = [k_p R_b^T (r_g - r_ee) + v_rel;  k_r R_b^T log3(R_g R_ee^T) + w_rel]

and the joint rates solve ``J_m qd = xi*`` in the damped least-squares sense, with a null-space
pull toward the nominal joint angles (the arm is redundant: 7 joints for 6 constraints)::

    qd* = J^T (J J^T + lambda^2 I)^-1 xi* + (I - J^+ J) k_n (q_nom - q)

``J_m`` is the arm block of the ee Jacobian in base axes: the base is actively held (free-flying),
so the arm moves the ee relative to a base that stays put. The result is scaled down as a whole,
direction kept, to the joint-rate limit.

Set-point anti-windup (``setpoint_leak`` > 0, paper 001's unknown target): the rates pass
through :class:`~.setpoint_leak.SetpointLeak` before the scaling (the same correction a learned
policy is served with). ``setpoint_leak = 0`` is the plain law above.

Failure-aware (``failure_aware``, paper 002's classical counterpart): the columns of the joints
the plant's health reports locked (``NavState.failed_joints``) are removed from ``J_m`` and
their rates set to zero, so the remaining joints alone solve for the twist (and the null-space
pull acts on them only). Unaware, the law keeps commanding the locked joint, as the untouched
policy of paper 002's case (a) does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from episode_loop.core.nav_state import NavState
from numpy.typing import ArrayLike, NDArray
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.core.validation import (
    finite_vector,
    require,
    require_non_negative,
    require_positive,
)

from .setpoint_leak import SetpointLeak, scale_to_limit

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class DlsConfig:
    """Damped-least-squares guidance.

    :param position_gain: 1/s.  :param attitude_gain: 1/s.
    :param damping: lambda, m (rad for the attitude rows).
    :param max_joint_rate: rad/s, the bound of every output rate.
    :param nullspace_gain: 1/s, pull toward the nominal joint angles.
    :param feedforward: add the goal's motion relative to the base.
    :param setpoint_leak: 1/s, pull of the commanded set-point toward the measured joints
        (anti-windup, see the module docstring; 0: off).
    :param model: the kinematic model guidance uses.
    :param failure_aware: drop the locked joints' columns (see the module docstring).
    """

    position_gain: float = 0.15
    attitude_gain: float = 0.15
    damping: float = 0.05
    max_joint_rate: float = 0.06
    nullspace_gain: float = 0.05
    feedforward: bool = True
    setpoint_leak: float = 0.0
    model: ServicerConfig = field(default_factory=ServicerConfig)
    failure_aware: bool = False

    def __post_init__(self) -> None:
        require_positive('dls.position_gain', self.position_gain)
        require_positive('dls.attitude_gain', self.attitude_gain)
        require_non_negative('dls.damping', self.damping)
        require_positive('dls.max_joint_rate', self.max_joint_rate)
        require_non_negative('dls.nullspace_gain', self.nullspace_gain)
        require_non_negative('dls.setpoint_leak', self.setpoint_leak)


def relative_goal_twist(nav: NavState, rotation: NDArray[np.float64] | None = None) -> Vector:
    """The goal frame's twist relative to the (moving) base, in base axes, (6,).

    ``v_rel = R_b^T (v_g - v_b - w_b x (r_g - r_b))``, ``w_rel = R_b^T (w_g - w_b)``: zero when
    the base spins with the target about a common axis (paper 000's synchronised base).

    :param rotation: ``nav.base_rotation``, when the caller has it already.
    """
    rotation = nav.base_rotation if rotation is None else rotation
    v_base = rotation.dot(nav.v[0:3])
    w_base = rotation.dot(nav.v[3:6])
    w0, w1, w2 = w_base.tolist()
    l0, l1, l2 = (nav.goal.translation - nav.q[0:3]).tolist()
    # w_b x lever on floats, as np.cross computes it (which costs ~15 us on 3-vectors)
    v_rel = nav.goal_twist[0:3] - v_base
    v_rel -= (w1 * l2 - w2 * l1, w2 * l0 - w0 * l2, w0 * l1 - w1 * l0)
    rotation_t = rotation.T
    return np.concatenate((rotation_t.dot(v_rel), rotation_t.dot(nav.goal_twist[3:6] - w_base)))


class DlsGuidance:
    """Callable ``NavState -> desired joint rates (n,)``, rad/s."""

    def __init__(self, config: DlsConfig | None = None,
                 nominal_joints: ArrayLike | None = None, arm_q0: ArrayLike | None = None,
                 period: float = 0.3) -> None:
        """:param arm_q0: (n,) the set-point the first segment starts from, rad (needed with
        ``setpoint_leak``). :param period: guidance period, s (the set-point's integration)."""
        self.config = config or DlsConfig()
        self.servicer = ServicerModel(self.config.model)
        n = self.servicer.layout.n_arm
        self._nominal = (np.zeros(n) if nominal_joints is None
                         else finite_vector('dls.nominal_joints', nominal_joints, n))
        self._damping = self.config.damping ** 2 * np.eye(6)
        self._identity = np.eye(n)
        self._leak = None
        if self.config.setpoint_leak > 0.0:
            require(arm_q0 is not None, 'dls.arm_q0', 'setpoint_leak needs the initial set-point')
            self._leak = SetpointLeak(self.config.setpoint_leak,
                                      finite_vector('dls.arm_q0', arm_q0, n), period)

    @property
    def uses_health(self) -> bool:
        """Whether it reads ``nav.failed_joints`` (the guidance node then joins the health)."""
        return self.config.failure_aware

    def __call__(self, nav: NavState) -> Vector:
        cfg = self.config
        servicer = self.servicer
        q = nav.q[:servicer.nq]
        ee = servicer.ee_placement(q)
        rotation = nav.base_rotation
        rotation_t = rotation.T
        jac_w = servicer.ee_jacobian(q)[:, servicer.layout.arm_v]
        jac = np.vstack((rotation_t.dot(jac_w[:3]), rotation_t.dot(jac_w[3:])))
        locked = self._locked_columns(nav) if cfg.failure_aware else []
        if locked:
            jac[:, locked] = 0.0      # the DLS then gives them no rate, the others the twist
        twist = np.concatenate((
            cfg.position_gain * rotation_t.dot(nav.goal.translation - ee.translation),
            cfg.attitude_gain * rotation_t.dot(pin.log3(nav.goal.rotation.dot(ee.rotation.T))),
        ))
        if cfg.feedforward:
            twist += relative_goal_twist(nav, rotation)
        pinv = jac.T.dot(np.linalg.inv(jac.dot(jac.T) + self._damping))
        rates = pinv.dot(twist)
        if cfg.nullspace_gain > 0.0:
            null = self._identity - pinv.dot(jac)
            rates += null.dot(cfg.nullspace_gain * (self._nominal - nav.joints))
        if self._leak is not None:
            rates = self._leak.correct(rates, nav.joints)
        if locked:
            rates[locked] = 0.0       # the null-space pull's and the leak's share on them
        rates = scale_to_limit(rates, cfg.max_joint_rate)
        if self._leak is not None:
            self._leak.advance(rates)
        return rates

    def _locked_columns(self, nav: NavState) -> list[int]:
        """Column indices of the reported locked joints; a joint the arm lacks is an error
        (the node counts it as a rejected health message before it gets here)."""
        n = self.servicer.layout.n_arm
        for joint in nav.failed_joints:
            if not 1 <= joint <= n:
                raise ValueError(f'failed_joints: joint {joint} does not exist (arm has {n})')
        return [joint - 1 for joint in nav.failed_joints]
