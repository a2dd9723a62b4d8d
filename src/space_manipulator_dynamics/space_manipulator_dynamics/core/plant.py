"""The simulated servicer: integrates the true dynamics, with payload spring and joint locks.

The plant owns the *true* model (it may carry a payload the controller does not know about).
Efforts are held constant over one step (zero-order hold, as from a digital controller).

Joint locks (paper 002): locking joint j is a brake. At the lock instant the joint rate is
removed by an internal impulse (``v+ = v - H^-1 S^T (S H^-1 S^T)^-1 S v``, ``S`` selecting the
locked rates) so momentum is conserved; afterwards the constraint ``qdd_j = 0`` is enforced by
projecting the unconstrained ABA acceleration the same way. Commands on locked joints do nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import (
    all_finite,
    finite_vector,
    require,
    require_non_negative,
    require_positive,
)

from .config import ServicerConfig
from .integrator import LieGroupRK4
from .model import ServicerModel

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class JointLock:
    """Lock arm joint ``joint`` (1-based, base to tip) at its angle at time ``time`` (s)."""

    joint: int
    time: float = 0.0

    def __post_init__(self) -> None:
        require(isinstance(self.joint, int) and not isinstance(self.joint, bool)
                and self.joint >= 1, 'lock.joint',
                f'must be a joint number >= 1, got {self.joint!r}')
        require_non_negative('lock.time', self.time)


@dataclass(frozen=True)
class PlantConfig:
    """The true servicer and how it is integrated.

    :param servicer: the true model (URDF, base mode, payload).
    :param dt: integration step = effort hold time, s (the controller period).
    :param locks: scheduled joint failures.
    """

    servicer: ServicerConfig = field(default_factory=ServicerConfig)
    dt: float = 0.01
    locks: tuple[JointLock, ...] = ()

    def __post_init__(self) -> None:
        require_positive('plant.dt', self.dt)


@dataclass(frozen=True)
class PlantSetup:
    """What ``plant_sim`` needs for one episode: the true servicer and its initial state.

    :param config: the true servicer and its integration.
    :param q0: initial configuration (nq,); empty: neutral.
    :param v0: initial velocity (nv,); empty: at rest.
    :param duration: the plant stops stepping at this time, s (0: never).
    """

    config: PlantConfig = field(default_factory=PlantConfig)
    q0: tuple[float, ...] = ()
    v0: tuple[float, ...] = ()
    duration: float = 0.0

    def build(self) -> ServicerPlant:
        return ServicerPlant(self.config, self.q0 or None, self.v0 or None)


class ServicerPlant:
    """True servicer state ``(q, v)`` at time ``t``, advanced by :meth:`step`."""

    def __init__(self, config: PlantConfig, q0: ArrayLike | None = None,
                 v0: ArrayLike | None = None, t0: float = 0.0) -> None:
        """Start at ``(q0, v0)`` (default: neutral configuration, at rest) at time ``t0``."""
        self.config = config
        self.servicer = ServicerModel(config.servicer)
        layout = self.servicer.layout
        for lock in config.locks:
            require(lock.joint <= layout.n_arm, 'lock.joint',
                    f'joint {lock.joint} does not exist (arm has {layout.n_arm})')
        self._model, self._data = self.servicer.model, self.servicer.data
        self._integrator = LieGroupRK4(self._model)
        self._pending_locks = sorted(config.locks, key=lambda lock: lock.time)
        self._locked: list[int] = []      # indices into v
        self._failed: list[int] = []      # the failed joints among them, 1-based
        self._free_flying = config.servicer.mode == 'free_flying'
        self._has_payload_joint = layout.payload_v is not None
        self._tau = np.zeros(self.servicer.nv)
        self.reset(self.servicer.configuration() if q0 is None else q0, v0, t0)

    def reset(self, q: ArrayLike, v: ArrayLike | None = None, t: float = 0.0) -> None:
        """Set the state (``v`` default: at rest); joints already locked stay locked."""
        q, v = self.servicer.check_state(q, np.zeros(self.servicer.nv) if v is None else v)
        v = v.copy()                      # the caller's arrays are neither kept nor changed
        v[self._locked] = 0.0
        self._set_state(q.copy(), v)
        self._t0 = float(t)
        self._steps = 0

    @property
    def t(self) -> float:
        """Sim time, s: ``t0 + k dt`` after k steps (a sum of dt's would drift by ulps)."""
        return self._t0 + self._steps * self.config.dt

    @property
    def q(self) -> Vector:
        return self._q.copy()

    @property
    def v(self) -> Vector:
        return self._v.copy()

    @property
    def state(self) -> tuple[Vector, Vector]:
        """``(q, v)`` without the copies of :attr:`q` and :attr:`v`, read-only (hot loops)."""
        return self._q, self._v

    def _set_state(self, q: Vector, v: Vector) -> None:
        q.flags.writeable = False         # handed out by ``state``: nobody may change them
        v.flags.writeable = False
        self._q, self._v = q, v

    @property
    def applied_effort(self) -> Vector:
        """(nv,) the generalized efforts of the last step (base wrench, arm torques), read-only."""
        view = self._tau.view()
        view.flags.writeable = False
        return view

    @property
    def locked_joints(self) -> tuple[int, ...]:
        """Locked arm joints, 1-based."""
        return tuple(index - self.servicer.layout.arm_v.start + 1 for index in self._locked)

    @property
    def failed_joints(self) -> tuple[int, ...]:
        """The joints' health now: those locked and those whose lock is due at ``t`` (their
        brake bites at the start of the next step), 1-based, in failure order. What
        ``plant_sim`` publishes with the state of a tick, and what in-process guidance is
        told, so both compositions learn of a failure at the same tick."""
        due = tuple(lock.joint for lock in self._pending_locks if lock.time <= self.t + 1e-12)
        return tuple(dict.fromkeys((*self._failed, *due)))

    def lock_joint(self, joint: int, failure: bool = True) -> None:
        """Brake arm joint ``joint`` (1-based) now, at its current angle: a failure (paper 002;
        in :attr:`failed_joints`), or not (a safe hold's brakes, which are no joint's fault)."""
        layout = self.servicer.layout
        require(1 <= joint <= layout.n_arm, 'lock.joint', f'joint {joint} does not exist')
        if failure and joint not in self._failed:
            self._failed.append(joint)
        index = layout.arm_v.start + joint - 1
        if index in self._locked:
            return
        self._locked.append(index)
        v = self._v + self._constraint_correction(self._q, self._v)
        v[self._locked] = 0.0           # exact zero, not 1e-17
        self._set_state(self._q, v)

    def step(self, joint_torque: ArrayLike, base_wrench: ArrayLike | None = None) -> None:
        """Advance one ``dt`` holding the efforts.

        :param joint_torque: (n_arm,) N m, base to tip.
        :param base_wrench: (6,) ``[force, torque]`` on the base, base frame, N and N m;
            ignored in ``free_floating`` mode (no base actuators).
        :raises ValueError: on NaN/Inf or wrong sizes; the state is left untouched.
        """
        layout = self.servicer.layout
        tau = np.zeros(self.servicer.nv)
        tau[layout.arm_v] = finite_vector('joint_torque', joint_torque, layout.n_arm)
        if base_wrench is not None:
            wrench = finite_vector('base_wrench', base_wrench, 6)
            if self._free_flying:
                tau[:6] = wrench
        while self._pending_locks and self._pending_locks[0].time <= self.t + 1e-12:
            self.lock_joint(self._pending_locks.pop(0).joint)
        self._tau = tau
        if self._locked or self._has_payload_joint:
            acceleration = self._acceleration
        else:                         # the common case, without a Python layer per stage
            model, data, aba = self._model, self._data, pin.aba

            def acceleration(q: Vector, v: Vector) -> Vector:
                return aba(model, data, q, v, tau)
        q, v = self._integrator.step(self._q, self._v, self.config.dt, acceleration)
        if not (all_finite(q) and all_finite(v)):
            raise ValueError(f'plant.state: integration diverged at t = {self.t:.3f} s; '
                             'state kept')
        self._set_state(q, v)
        self._steps += 1

    # --- dynamics seen by the integrator ---------------------------------------------------
    def _acceleration(self, q: Vector, v: Vector) -> Vector:
        tau = self._tau
        payload_v = self.servicer.layout.payload_v
        if payload_v is not None:
            tau = tau.copy()
            tau[payload_v] = self._ball_joint_torque(q, v)
        a = pin.aba(self._model, self._data, q, v, tau)
        if self._locked:
            a = a + self._constraint_correction(q, a)
            a[self._locked] = 0.0     # exact: a locked joint must not creep by round-off
        return a

    def _ball_joint_torque(self, q: Vector, v: Vector) -> Vector:
        """Torsional spring-damper of the payload ball joint: ``-K log(R) - D w``."""
        payload = self.config.servicer.payload
        layout = self.servicer.layout
        rotation = pin.Quaternion(q[layout.payload_q]).toRotationMatrix()
        return -payload.stiffness * pin.log3(rotation) - payload.damping * v[layout.payload_v]

    def _constraint_correction(self, q: Vector, x: Vector) -> Vector:
        """``-H^-1 S^T (S H^-1 S^T)^-1 S x``: the change that zeroes ``x`` on locked joints.

        Applied to an acceleration it is the brake torque's effect; to a velocity, the
        braking impulse's. Either way it is an internal effort, so momentum is unchanged.
        """
        minv = self.servicer.inverse_mass_matrix(q)
        cols = minv[:, self._locked]
        return -cols @ np.linalg.solve(cols[self._locked, :], x[self._locked])
