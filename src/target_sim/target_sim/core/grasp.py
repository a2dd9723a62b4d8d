"""Grasp point on the target face and the desired end-effector pose and twist.

Notation (``aMb`` is the pose of frame ``b`` in frame ``a``, a ``pin.SE3``)::

    o    world frame                    t    target frame (geometry.py), origin at the CoM
    g    grasp frame: origin on the servicer-facing face x_t = -h/2, axes = target axes,
         so the grasp x axis is the target +x axis and points *into* the target
    ee   the desired end-effector (goal) frame, rigidly attached to the grasp frame

Paper 000 sets the goal ``[x, y, z]_ee = [x, y, z]_grasp - [0.4, 0, 0]``; the offset is taken in
the grasp frame, so the goal stands 0.4 m off the face on the servicer side, on the grasp
normal, whatever the target attitude::

    oMee = oMt * tMg * gMee,    gMee = (I, [-standoff, 0, 0])

The goal frame has the grasp frame's axes (x towards the target). If the servicer's ee frame
approaches along another axis, compose the constant rotation between the two on the right.

Because the goal is fixed to the target, its world velocity is that of a point of a rigid body
(the guidance feed-forward of paper 000's pose tracking)::

    v_ee = v_com + w x (p_ee - p_com),    w_ee = w        (all world axes)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import finite_vector, require, require_non_negative

from .geometry import TargetGeometry

Vector = NDArray[np.float64]

#: Paper 000: the goal stands 0.4 m off the grasp point along the grasp normal, m.
DEFAULT_STANDOFF = 0.4


def grasp_on_face(geometry: TargetGeometry, y: float, z: float) -> pin.SE3:
    """Grasp placement ``tMg`` at ``(y, z)`` (m, target axes) on the servicer-facing face.

    :raises ValueError: naming ``grasp`` when ``(y, z)`` lies outside the face disk.
    """
    y, z = finite_vector('grasp', (y, z), 2).tolist()
    require(np.hypot(y, z) <= geometry.radius, 'grasp',
            f'(y, z) = ({y}, {z}) lies outside the face of radius {geometry.radius} m')
    return _on_face(geometry, y, z)


def _on_face(geometry: TargetGeometry, y: float, z: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array((geometry.face_offset, y, z)))


def sample_grasp_point(geometry: TargetGeometry, rng: np.random.Generator,
                       max_radius_fraction: float = 0.6) -> pin.SE3:
    """A grasp placement ``tMg`` uniform (per unit area) over a disk centred on the face.

    Area-uniform: the radius is ``R sqrt(u)`` with ``u ~ U(0, 1)`` (the fraction of the disk
    area within radius ``r`` is ``(r / R)^2``), the polar angle uniform in [0, 2 pi).

    :param geometry: the target; the disk is on the face x_t = ``geometry.face_offset``.
    :param rng: the caller's generator (STYLE principle 4); draws two uniforms.
    :param max_radius_fraction: disk radius ``R`` as a fraction of the target radius, in
        (0, 1]; 0.6 keeps the grasp away from the rim.
    """
    require(isinstance(rng, np.random.Generator), 'rng', 'must be a numpy.random.Generator')
    fraction = max_radius_fraction
    require(bool(np.isfinite(fraction)) and 0.0 < fraction <= 1.0, 'max_radius_fraction',
            f'must be in (0, 1], got {fraction!r}')
    u, phase = rng.random(2)
    radius = fraction * geometry.radius * np.sqrt(u)
    angle = 2.0 * np.pi * phase
    return _on_face(geometry, radius * np.cos(angle), radius * np.sin(angle))


def desired_ee_pose(target_pose: pin.SE3, grasp_in_target: pin.SE3,
                    standoff: float = DEFAULT_STANDOFF) -> pin.SE3:
    """World pose of the goal frame ``oMee = oMt * tMg * (I, [-standoff, 0, 0])``.

    :param target_pose: ``oMt``, the target's world pose.
    :param grasp_in_target: ``tMg``, e.g. from ``sample_grasp_point``.
    :param standoff: distance of the goal from the grasp point along ``-x_g``, m (>= 0).
    """
    require_non_negative('standoff', standoff)
    grasp_m_ee = pin.SE3(np.eye(3), np.array((-float(standoff), 0.0, 0.0)))
    return target_pose * grasp_in_target * grasp_m_ee


def desired_ee_twist(target_pose: pin.SE3, target_linear_velocity_world: ArrayLike,
                     target_angular_velocity_world: ArrayLike,
                     ee_goal_position_world: ArrayLike) -> tuple[Vector, Vector]:
    """World linear (3,) and angular (3,) velocity of a goal point fixed to the target.

    :param target_pose: ``oMt``; its translation is the centre of mass, m.
    :param target_linear_velocity_world: (3,) centre-of-mass velocity, world axes, m/s.
    :param target_angular_velocity_world: (3,) target angular velocity, world axes, rad/s.
    :param ee_goal_position_world: (3,) the goal origin, e.g. ``desired_ee_pose(...)
        .translation``, m.
    :returns: ``(v_ee, w_ee)``: m/s and rad/s, world axes.
    """
    v_com = finite_vector('target_linear_velocity_world', target_linear_velocity_world, 3)
    w = finite_vector('target_angular_velocity_world', target_angular_velocity_world, 3)
    p_ee = finite_vector('ee_goal_position_world', ee_goal_position_world, 3)
    lever = p_ee - target_pose.translation
    return v_com + np.cross(w, lever), w.copy()
