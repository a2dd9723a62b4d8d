"""Can the arm reach a pose with some joints locked? Inverse kinematics over the free joints.

Paper 002 says a failure of joints 2-4 shrinks the workspace "to the point that the end-effector
rarely reaches the goal". This measures it per episode instead: damped Gauss-Newton on the
ee pose error (``log6`` of ``oMee^-1 oMgoal``), over the free arm joints only, the base held
where it is (the free-flying base holds its station), from the start configuration and from
``restarts`` random ones (the free joints uniform in [-pi, pi]); the best pose found is kept.

It is kinematics only: no joint limit is applied (the URDF's are +-2 pi, none in effect) and
collisions (arm with itself, with the base, with the target) are not checked, so "reachable"
is an upper bound on what any guidance could do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .model import ServicerModel

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class Reach:
    """The best pose the free joints reach: its ee pose and joints, from which start."""

    ee: pin.SE3
    q: Vector
    position_error: float        # m, |r_goal - r_ee|
    attitude_error: float        # rad, |log3(R_goal R_ee^T)|


def reach(servicer: ServicerModel, q: Sequence[float], locked: Sequence[int], goal: pin.SE3,
          rng: np.random.Generator, restarts: int = 8, iterations: int = 300,
          damping: float = 1e-3, max_step: float = 0.2) -> Reach:
    """The closest the ee gets to ``goal`` (world) moving only the unlocked arm joints.

    :param q: (nq,) the configuration: base pose (kept) and the arm's angles (the locked
        joints' are kept, the others are the first start).
    :param locked: the locked arm joints, 1-based.
    :param rng: draws the random starts.
    """
    layout = servicer.layout
    q = np.array(q, dtype=float)
    n = layout.n_arm
    free = [i for i in range(n) if i + 1 not in set(locked)]
    arm_q0 = layout.arm_q.start
    arm_v0 = layout.arm_v.start
    starts = [q[layout.arm_q].copy()]
    for _ in range(restarts):
        start = q[layout.arm_q].copy()
        start[free] = rng.uniform(-np.pi, np.pi, len(free))
        starts.append(start)
    best: Reach | None = None
    for start in starts:
        trial = q.copy()
        trial[layout.arm_q] = start
        for _ in range(iterations):
            ee = servicer.ee_placement(trial)
            error = pin.log6(ee.actInv(goal)).vector          # in the ee frame
            if np.linalg.norm(error) < 1e-9:
                break
            jac = pin.computeFrameJacobian(servicer.model, servicer.data, trial,
                                           servicer.ee_frame_id, pin.LOCAL)
            cols = jac[:, [arm_v0 + i for i in free]]
            step = cols.T @ np.linalg.solve(cols @ cols.T + damping * np.eye(6), error)
            size = float(np.linalg.norm(step))
            if size > max_step:           # a trust region: far from the goal, GN overshoots
                step *= max_step / size
            trial[[arm_q0 + i for i in free]] += step
        ee = servicer.ee_placement(trial)
        found = Reach(ee, trial, float(np.linalg.norm(goal.translation - ee.translation)),
                      float(np.linalg.norm(pin.log3(goal.rotation @ ee.rotation.T))))
        if best is None or (found.position_error + found.attitude_error
                            < best.position_error + best.attitude_error):
            best = found
    assert best is not None
    return best
