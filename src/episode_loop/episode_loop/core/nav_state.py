"""What guidance sees each step: the navigation estimate of servicer and goal."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class NavState:
    """Navigation states at time ``t`` (perfect, or through a measurement model).

    :param t: s.
    :param q: (7 + n,) servicer configuration: base position, quaternion (x, y, z, w), joints.
    :param v: (6 + n,) base twist in the base frame, joint rates.
    :param goal: desired end-effector pose, world.
    :param goal_twist: (6,) ``[v, w]`` of the goal frame in world axes (rigid with the target).
    :param failed_joints: arm joints (1-based) the plant's health reports locked; only a
        failure-aware guidance law reads it (the controller is never told).
    """

    t: float
    q: Vector
    v: Vector
    goal: pin.SE3
    goal_twist: Vector
    failed_joints: tuple[int, ...] = ()

    @property
    def base_rotation(self) -> NDArray[np.float64]:
        return pin.Quaternion(self.q[3:7]).toRotationMatrix()

    @property
    def joints(self) -> Vector:
        return self.q[7:]

    @property
    def joint_rates(self) -> Vector:
        return self.v[6:]
