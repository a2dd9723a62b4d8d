"""The motion-synchronisation task's errors and thresholds (paper 000, paper 001 eq. (9)).

Notation: ``oMb`` base pose, ``oMee`` end-effector pose, ``oMg`` goal (desired ee) pose, all in
the world frame. The position error ``r~ = r_g - r_ee`` is split along and across the base x
axis (``e_pax``, ``e_ptx``); the attitude error is the angle of ``R_ee^T R_g`` (axis-angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from spacegnc_util.core.validation import require_positive

Vector = NDArray[np.float64]


@dataclass(frozen=True)
class Thresholds:
    """Success region (paper 000): 5 cm along, 5 cm across the base x axis, 5 deg.

    :param position: m, applied to both ``along`` and ``across``.
    :param attitude_deg: deg.
    :param hold_time: s the errors must stay inside, continuously, for success (paper 001).
    """

    position: float = 0.05
    attitude_deg: float = 5.0
    hold_time: float = 30.0

    def __post_init__(self) -> None:
        require_positive('thresholds.position', self.position)
        require_positive('thresholds.attitude_deg', self.attitude_deg)
        require_positive('thresholds.hold_time', self.hold_time)

    def inside(self, errors: PoseErrors) -> bool:
        """All three errors strictly below their thresholds."""
        return (errors.along < self.position and errors.across < self.position
                and errors.attitude < np.deg2rad(self.attitude_deg))


class PoseErrors(NamedTuple):
    """End-effector errors with respect to the goal."""

    along: float       # |r~ . x_b|, m (e_pax)
    across: float      # |r~ - (r~ . x_b) x_b|, m (e_ptx)
    attitude: float    # rad (e_alpha)
    position: float    # |r~|, m


def pose_errors(base_rotation: NDArray[np.float64], ee: pin.SE3, goal: pin.SE3) -> PoseErrors:
    """Errors of ``ee`` w.r.t. ``goal`` (world poses), split on the base x axis ``R_b[:, 0]``."""
    # math.sqrt(x.dot(x)) is what np.linalg.norm computes on a vector, without its ~2 us wrapper
    error = goal.translation - ee.translation
    along = float(error.dot(base_rotation[:, 0]))
    norm = math.sqrt(error.dot(error))
    across = math.sqrt(max(norm * norm - along * along, 0.0))
    angle = pin.log3(ee.rotation.T.dot(goal.rotation))
    return PoseErrors(abs(along), across, math.sqrt(angle.dot(angle)), norm)
