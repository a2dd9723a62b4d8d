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

The plant steps 42 000 times per 420 s episode on 13-vectors, where a numpy call costs far more
than its arithmetic (~0.3 us against ~10 ns), so the step is laid out to make as few calls as the
formulas allow: the four stages' ``(k_i, a_i)`` pairs live in one preallocated row each, so
``theta_i = c k_(i-1)`` and ``v_i = v + c a_(i-1)`` come from one multiply of a row, and the final
weighted sums of both are one (4,) x (4, 2 nv) product; the bracket series runs on Python floats.
The result is the textbook RKMK4 up to rounding (a test compares it with the plain formulas).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Vector = NDArray[np.float64]
Acceleration = Callable[[Vector, Vector], Vector]
BlockDexpinv = Callable[[list[float], list[float]], list[float]]


def _se3_dexpinv(t: list[float], x: list[float]) -> list[float]:
    """``xi + [T, xi] / 2 + [T, [T, xi]] / 12`` for twists ``[v, w]``, where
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
    return [x0 + (0.5 * c0 + d0 / 12.0), x1 + (0.5 * c1 + d1 / 12.0),
            x2 + (0.5 * c2 + d2 / 12.0), x3 + (0.5 * c3 + d3 / 12.0),
            x4 + (0.5 * c4 + d4 / 12.0), x5 + (0.5 * c5 + d5 / 12.0)]


def _so3_dexpinv(t: list[float], x: list[float]) -> list[float]:
    """``xi + [T, xi] / 2 + [T, [T, xi]] / 12`` for rotation vectors (``[a, b] = a x b``)."""
    t0, t1, t2 = t
    x0, x1, x2 = x
    c0, c1, c2 = t1 * x2 - t2 * x1, t2 * x0 - t0 * x2, t0 * x1 - t1 * x0
    d0, d1, d2 = t1 * c2 - t2 * c1, t2 * c0 - t0 * c2, t0 * c1 - t1 * c0
    return [x0 + (0.5 * c0 + d0 / 12.0), x1 + (0.5 * c1 + d1 / 12.0),
            x2 + (0.5 * c2 + d2 / 12.0)]


class LieGroupRK4:
    """RKMK4 step for ``qdot = q . v`` (body-frame ``v``), ``vdot = acceleration(q, v)``.

    One instance per model and caller: the stage rows are reused from step to step (nothing
    handed back points into them).
    """

    def __init__(self, model: pin.Model) -> None:
        self._model = model
        nv = self._nv = model.nv
        #: ``(start, stop, dexpinv)`` of each non-commutative block of the tangent vector
        self._blocks: list[tuple[int, int, BlockDexpinv]] = []
        for joint in model.joints[1:]:
            if joint.shortname() == 'JointModelFreeFlyer':
                self._blocks.append((joint.idx_v, joint.idx_v + 6, _se3_dexpinv))
            elif joint.shortname() == 'JointModelSpherical':
                self._blocks.append((joint.idx_v, joint.idx_v + 3, _so3_dexpinv))
            elif joint.nq != joint.nv:
                raise ValueError(f'integrator: joint type {joint.shortname()} is not supported')
        # Row i = [k_i (dexp^-1 of the stage velocity, body tangent), a_i], i = 1..4.
        self._rows = np.empty((4, 2 * nv))
        self._k = [row[:nv] for row in self._rows]
        self._a = [row[nv:] for row in self._rows]
        self._weights = np.array([1.0, 2.0, 2.0, 1.0]) / 6.0
        self._scales_dt = float('nan')
        self._scale_rows(1.0)                    # sets _scales

    def _scale_rows(self, dt: float) -> tuple[Vector, Vector, Vector]:
        """``dt / 2``, ``dt`` (as (2 nv,) rows: an array times an array is ~2x cheaper than an
        array times a Python float) and the weights times ``dt``, cached for the last ``dt``."""
        if dt != self._scales_dt:
            self._scales_dt = dt
            self._scales = (np.full(2 * self._nv, 0.5 * dt), np.full(2 * self._nv, dt),
                            self._weights * dt)
        return self._scales

    def step(self, q: Vector, v: Vector, dt: float,
             acceleration: Acceleration) -> tuple[Vector, Vector]:
        """Advance ``(q, v)`` by ``dt``; ``acceleration`` is evaluated 4 times.

        Stages (``theta_1 = 0``, so ``k_1 = v``): ``k_i = dexp^-1_{-theta_i}(v_i)`` with
        ``theta_2 = dt k_1 / 2``, ``theta_3 = dt k_2 / 2``, ``theta_4 = dt k_3`` and
        ``v_i = v + (same factor) a_(i-1)``, ``a_i = acceleration(q . exp(theta_i), v_i)``;
        then ``q . exp(dt (k_1 + 2 k_2 + 2 k_3 + k_4) / 6)`` and ``v + dt (a_1 + 2 a_2 + 2 a_3
        + a_4) / 6``. Unrolled on locals: each stage is ~10 Python-level operations.
        """
        integrate, model, nv, blocks = pin.integrate, self._model, self._nv, self._blocks
        rows, ks, accelerations = self._rows, self._k, self._a
        half, full, weights = self._scale_rows(dt)
        ks[0][...] = v
        accelerations[0][...] = acceleration(q, v)
        for i, scale in ((1, half), (2, half), (3, full)):
            stage = rows[i - 1] * scale          # [theta_i, scale a_(i-1)], one call for both
            velocity = stage[nv:]
            velocity += v
            accelerations[i][...] = acceleration(integrate(model, q, stage[:nv]), velocity)
            k = ks[i]
            k[...] = velocity
            if blocks:
                values = stage.tolist()
                for start, stop, dexpinv in blocks:
                    k[start:stop] = dexpinv(values[start:stop], values[nv + start:nv + stop])
        total = weights.dot(rows)                # [theta, v_next - v]
        v_next = total[nv:]
        v_next += v
        return integrate(model, q, total[:nv]), v_next
