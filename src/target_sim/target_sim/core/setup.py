"""What ``target_sim`` needs for one episode, and the goal it publishes."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from space_manipulator_dynamics.core.visuals import Shape
from spacegnc_util.core.validation import finite_vector, require_positive

from .dynamics import TargetConfig, TargetSim
from .grasp import desired_ee_pose


@dataclass(frozen=True)
class TargetSetup:
    """The target's initial state, the grasp point and the goal standoff.

    :param config: geometry and initial state.
    :param grasp_point: (3,) grasp point in the target frame, m (on the servicer-facing face).
    :param standoff: desired ee distance in front of the grasp point, m (paper 000: 0.4).
    :param period: integration and publication period, s.
    """

    config: TargetConfig = field(default_factory=TargetConfig)
    grasp_point: tuple[float, float, float] = (-0.25, 0.0, 0.0)
    standoff: float = 0.4
    period: float = 0.1

    def __post_init__(self) -> None:
        finite_vector('grasp_point', self.grasp_point, 3)
        require_positive('period', self.period)

    @property
    def grasp(self) -> pin.SE3:
        """Grasp frame in the target frame (axes aligned with the target's)."""
        return pin.SE3(np.eye(3), np.array(self.grasp_point, dtype=float))

    def build(self) -> TargetSim:
        return TargetSim(self.config)

    def goal(self, target: TargetSim) -> pin.SE3:
        """Desired ee pose now, world."""
        return target.pose * self._goal_in_target

    @cached_property
    def _goal_in_target(self) -> pin.SE3:
        """``tMee``, the goal in the target frame: constant, so built once (the loop asks for
        the goal every monitor sample). Not a field: equality, hashing and files ignore it."""
        return desired_ee_pose(pin.SE3.Identity(), self.grasp, self.standoff)


def goal_twist(target_pose: pin.SE3, target_twist_body: NDArray[np.float64],
               goal: pin.SE3) -> NDArray[np.float64]:
    """World twist ``[v, w]`` (6,) of a frame rigid with the target, from the target's
    body-frame twist ``[v_t, w_t]``: ``w = R w_t``, ``v = R v_t + w x (r_goal - r_t)``."""
    rotation = target_pose.rotation
    omega = rotation.dot(target_twist_body[3:6])
    w0, w1, w2 = omega.tolist()
    l0, l1, l2 = (goal.translation - target_pose.translation).tolist()
    # w x lever on floats: np.cross costs ~10 us on 3-vectors, for 6 products
    linear = rotation.dot(target_twist_body[0:3])
    linear += (w1 * l2 - w2 * l1, w2 * l0 - w0 * l2, w0 * l1 - w1 * l0)
    return np.concatenate((linear, omega))


def target_shapes(target: TargetSim, goal: pin.SE3) -> list[Shape]:
    """The target (body cylinder along x, two panels) and the goal frame, world poses."""
    geometry = target.config.geometry
    pose = target.pose
    along_x = pin.SE3(pin.exp3(np.array([0.0, np.pi / 2, 0.0])), np.zeros(3))  # z -> x
    panel_offset = geometry.radius + geometry.panel_span / 2
    thin = 0.02
    shapes = [Shape('body', 'cylinder', (2 * geometry.radius, 2 * geometry.radius,
                                         geometry.height), pose * along_x)]
    for side, sign in (('panel_left', 1.0), ('panel_right', -1.0)):
        shapes.append(Shape(side, 'box', (thin, geometry.panel_span, geometry.panel_width),
                            pose * pin.SE3(np.eye(3), np.array([0.0, sign * panel_offset, 0.0]))))
    # The goal as a slim box pointing along its approach (x) axis.
    shapes.append(Shape('goal', 'box', (0.2, 0.02, 0.02),
                        goal * pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.0]))))
    return shapes
