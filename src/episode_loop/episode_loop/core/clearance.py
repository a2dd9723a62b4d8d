"""The arm's clearance to the target and to its own base: coal's signed distances between the
7-DOF servicer's link capsules and the target's body and panels (issue 15).

One scene serves the monitor (the true servicer, in process and in the ``episode_monitor``
node) and the safety filter (guidance's model, ``drl_guidance.core.pair_rates``). The target's
pose comes from the goal, rigid with it: ``oMt = oMee * (tMg * gMee)^-1``, so a node that hears
the goal needs no other target input. The arm's link-link pairs are left out: the wrist's
capsules sit 3 cm apart when straight by design; what is checked is the arm against the target
and its base.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from space_manipulator_dynamics.core.collision import ARM_LINKS_7DOF, CollisionScene
from space_manipulator_dynamics.core.config import ServicerConfig, resolve_urdf
from space_manipulator_dynamics.core.model import load_urdf_model
from target_sim.core.geometry import target_obstacles
from target_sim.core.grasp import desired_ee_pose

from .episode_setup import TargetShape


def target_scene(servicer: ServicerConfig, shape: TargetShape) -> CollisionScene:
    """``servicer``'s arm links and base against ``shape``'s body and panels."""
    return CollisionScene(load_urdf_model(servicer), resolve_urdf(servicer.urdf), ARM_LINKS_7DOF,
                          obstacles=target_obstacles(shape.target), self_collision=False)


def target_in_goal(shape: TargetShape) -> pin.SE3:
    """``eeMt``: the target frame in the goal frame."""
    grasp = pin.SE3(np.eye(3), np.asarray(shape.grasp_point, dtype=float))
    return desired_ee_pose(pin.SE3.Identity(), grasp, shape.standoff).inverse()


class Clearance(NamedTuple):
    """The smallest clearance at one instant: ``distance`` m (< 0: contact), its ``pair``."""

    distance: float
    pair: str


#: What an episode without a clearance check reports.
NOT_MEASURED = Clearance(float('inf'), '')

class ClearanceMonitor:
    """The smallest clearance of an episode, read at the checks (one per guidance period)."""

    def __init__(self, servicer: ServicerConfig, shape: TargetShape) -> None:
        self.scene = target_scene(servicer, shape)
        self._nq = self.scene.model.nq
        self._target_in_goal = target_in_goal(shape)
        self.smallest = NOT_MEASURED

    def check(self, q: NDArray[np.float64], goal: pin.SE3) -> Clearance:
        """The clearance at the servicer's ``q`` and the true ``goal``; keeps the smallest."""
        k, distance = self.scene.closest(q[:self._nq], goal * self._target_in_goal)
        now = Clearance(distance, '-'.join(self.scene.pairs[k]))
        if now.distance < self.smallest.distance:
            self.smallest = now
        return now
