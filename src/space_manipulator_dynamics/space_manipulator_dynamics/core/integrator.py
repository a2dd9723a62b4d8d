"""Fourth-order Runge-Kutta-Munthe-Kaas integration on a model's configuration Lie group.

The configuration of a free-flyer model lives on SE(3) x R^n (x SO(3) for a ball joint), not in
R^nq: ``q + v dt`` would denormalise the quaternion. Pinocchio's ``integrate(q, w)`` is
``q . exp(w)`` (right composition, body-frame tangent ``w``), so we write ``q(t) = q0 . exp(T(t))``
and integrate the Lie-algebra coordinate ``T`` with classical RK4 (Munthe-Kaas 1998). For a
body-frame velocity ``xi`` the coordinate obeys ``dT/dt = dexp^-1_{-T}(xi)
= xi + [T, xi] / 2 + [T, [T, xi]] / 12 + O(|T|^4)``; RKMK4 needs the series up to the double
bracket (without it attitude errors shrink 8x, not 16x, per halving of dt: a test checks the
order). Euclidean joints have a zero bracket, so only the free-flyer (se(3)) and ball-joint
(so(3)) blocks of the tangent vector get the correction.

The plant steps 6000 times per simulated minute on 13-vectors, where a numpy call costs far more
than its arithmetic: the step makes as few calls as the formulas allow (in-place updates, the
bracket series on Python floats), with the floating-point operations of the textbook form in
its order, so the results are those of the plain formulas bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Vector = NDArray[np.float64]
Acceleration = Callable[[Vector, Vector], Vector]
BlockDexpinv = Callable[[list[float], list[float], float], list[float]]


def _se3_dexpinv(t: list[float], x: list[float], dt: float) -> list[float]:
    """``dt (xi + [T, xi] / 2 + [T, [T, xi]] / 12)`` for twists ``[v, w]``, where
    ``[a, b] = [w_a x v_b + v_a x w_b, w_a x w_b]``.

    Written on Python floats: ~1 us, against ~100 us for the same with ``np.cross``.
    """
    t0, t1, t2, t3, t4, t5 = t
    x0, x1, x2, x3, x4, x5 = x
    # c = [T, xi]
    c0 = t4 * x2 - t5 * x1 + t1 * x5 - t2 * x4
    c1 = t5 * x0 - t3 * x2 + t2 * x3 - t0 * x5
    c2 = t3 * x1 - t4 * x0 + t0 * x4 - t1 * x3
    c3 = t4 * x5 - t5 * x4
    c4 = t5 * x3 - t3 * x5
    c5 = t3 * x4 - t4 * x3
    # d = [T, c]
    d0 = t4 * c2 - t5 * c1 + t1 * c5 - t2 * c4
    d1 = t5 * c0 - t3 * c2 + t2 * c3 - t0 * c5
    d2 = t3 * c1 - t4 * c0 + t0 * c4 - t1 * c3
    d3 = t4 * c5 - t5 * c4
    d4 = t5 * c3 - t3 * c5
    d5 = t3 * c4 - t4 * c3
    h, k = 0.5 * dt, dt / 12.0
    return [x0 * dt + (h * c0 + k * d0), x1 * dt + (h * c1 + k * d1),
            x2 * dt + (h * c2 + k * d2), x3 * dt + (h * c3 + k * d3),
            x4 * dt + (h * c4 + k * d4), x5 * dt + (h * c5 + k * d5)]


def _so3_dexpinv(t: list[float], x: list[float], dt: float) -> list[float]:
    """``dt (xi + [T, xi] / 2 + [T, [T, xi]] / 12)`` for rotation vectors (``[a, b] = a x b``)."""
    t0, t1, t2 = t
    x0, x1, x2 = x
    c0, c1, c2 = t1 * x2 - t2 * x1, t2 * x0 - t0 * x2, t0 * x1 - t1 * x0
    d0, d1, d2 = t1 * c2 - t2 * c1, t2 * c0 - t0 * c2, t0 * c1 - t1 * c0
    h, k = 0.5 * dt, dt / 12.0
    return [x0 * dt + (h * c0 + k * d0), x1 * dt + (h * c1 + k * d1),
            x2 * dt + (h * c2 + k * d2)]


class LieGroupRK4:
    """RKMK4 step for ``qdot = q . v`` (body-frame ``v``), ``vdot = acceleration(q, v)``."""

    def __init__(self, model: pin.Model) -> None:
        self._model = model
        self._blocks: list[tuple[slice, BlockDexpinv]] = []
        for joint in model.joints[1:]:
            block = slice(joint.idx_v, joint.idx_v + joint.nv)
            if joint.shortname() == 'JointModelFreeFlyer':
                self._blocks.append((block, _se3_dexpinv))
            elif joint.shortname() == 'JointModelSpherical':
                self._blocks.append((block, _so3_dexpinv))
            elif joint.nq != joint.nv:
                raise ValueError(f'integrator: joint type {joint.shortname()} is not supported')

    def _dexpinv(self, theta: Vector, xi: Vector, dt: float) -> Vector:
        """``dt dexp^-1_{-theta}(xi)`` to the double bracket on the non-commutative blocks."""
        out = xi * dt
        for block, dexpinv in self._blocks:
            out[block] = dexpinv(theta[block].tolist(), xi[block].tolist(), dt)
        return out

    def step(self, q: Vector, v: Vector, dt: float,
             acceleration: Acceleration) -> tuple[Vector, Vector]:
        """Advance ``(q, v)`` by ``dt``; ``acceleration`` is evaluated 4 times."""
        integrate = pin.integrate
        model = self._model
        half = 0.5 * dt
        a1 = acceleration(q, v)
        theta = v * half
        v2 = a1 * half
        v2 += v
        a2 = acceleration(integrate(model, q, theta), v2)
        k2 = self._dexpinv(theta, v2, dt)
        theta = k2 * 0.5
        v3 = a2 * half
        v3 += v
        a3 = acceleration(integrate(model, q, theta), v3)
        k3 = self._dexpinv(theta, v3, dt)
        v4 = a3 * dt
        v4 += v
        a4 = acceleration(integrate(model, q, k3), v4)
        k4 = self._dexpinv(k3, v4, dt)
        # q: (k1 + 2 (k2 + k3) + k4) / 6 with k1 = v dt; v: the same weights on the a's. In
        # place, in the order the sums are written (IEEE + and * commute but do not associate).
        k2 += k3
        k2 *= 2.0
        k2 += v * dt
        k2 += k4
        k2 /= 6.0
        v_next = a2 + a3              # the a's may be the caller's: not touched
        v_next *= 2.0
        v_next += a1
        v_next += a4
        v_next *= dt / 6.0
        v_next += v
        return integrate(model, q, k2), v_next
