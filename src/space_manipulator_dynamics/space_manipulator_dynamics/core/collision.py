"""Collision geometry of the servicer and its obstacles: Pinocchio's GeometryModel with coal.

Paper 003 checks "convex geometries" (MATLAB's ``checkCollision``, a boolean GJK test): the arm as
4 cm cylinders, the base as a box, the target as convex hulls. Here every shape is a coal shape
in one :class:`pinocchio.GeometryModel`, and each tick gives the *signed* distance of every
monitored pair with its witness points (coal's GJK/EPA: negative when the shapes overlap), so a
collision is ``distance < 0`` and a guidance law or a safety filter can use the clearance.

Shapes:

* arm links: each checked link's URDF ``<collision>`` cylinder becomes a **capsule** on the same
  axis segment with the same radius (the cylinder swept by a sphere: it contains the cylinder,
  so a clear capsule means a clear cylinder, and its distance is smooth along the link);
* the base: the base link's URDF ``<collision>`` box, moving with the free-flyer;
* obstacles (the target's body, its solar arrays): boxes and cylinders fixed in an obstacle
  frame whose world pose is given every tick (:meth:`CollisionScene.update`).

Pairs (``CollisionScene.pairs``, arm shape first): link-base for every checked link except the
one attached to the base (its joint's parent is the base; they touch by design), link-obstacle
for every link and obstacle, and link-link for non-adjacent links (neither is the other's
parent; ``self_collision``). Adjacent links share a joint and overlap there by construction.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from spacegnc_util.core.validation import require

Vector = NDArray[np.float64]
Matrix = NDArray[np.float64]

#: Links of paper 003's arm whose geometry is checked.
ARM_LINKS_3DOF = ('link1', 'link2', 'link3')
#: Links of the 7-DOF servicer's arm whose geometry is checked.
ARM_LINKS_7DOF = tuple(f'link{i}' for i in range(1, 8))


@dataclass(frozen=True)
class BoxObstacle:
    """A box rigid with an obstacle frame (the target's).

    :param name: e.g. ``body``, ``array``.
    :param size: (3,) full edge lengths along the obstacle frame's axes, m (> 0).
    :param center: (3,) box centre in the obstacle frame, m.
    """

    name: str
    size: tuple[float, float, float]
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        size = np.asarray(self.size, dtype=float)
        require(size.shape == (3,) and bool(np.all(np.isfinite(size))), f'{self.name}.size',
                f'expected 3 finite edge lengths, got {self.size!r}')
        require(bool(np.all(size > 0.0)), f'{self.name}.size',
                f'a degenerate box: every edge must be > 0 m, got {self.size!r}')
        _check_center(self.name, self.center)

    def shape(self) -> coal.Box:
        return coal.Box(*map(float, self.size))

    def placement(self) -> pin.SE3:
        """The box in the obstacle frame (axes kept)."""
        return pin.SE3(np.eye(3), np.asarray(self.center, dtype=float))


@dataclass(frozen=True)
class CylinderObstacle:
    """A solid cylinder rigid with an obstacle frame, its axis along the frame's x (the
    paper-000 target's body: :func:`target_sim.core.geometry.target_obstacles`).

    :param name: e.g. ``body``.
    :param radius: m (> 0).  :param length: along x, m (> 0).
    :param center: (3,) the cylinder's centre in the obstacle frame, m.
    """

    name: str
    radius: float
    length: float
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for field_name in ('radius', 'length'):
            value = getattr(self, field_name)
            require(bool(np.isfinite(value)) and value > 0.0, f'{self.name}.{field_name}',
                    f'a degenerate cylinder: must be a finite length > 0 m, got {value!r}')
        _check_center(self.name, self.center)

    def shape(self) -> coal.Cylinder:
        return coal.Cylinder(float(self.radius), float(self.length))

    def placement(self) -> pin.SE3:
        """coal's cylinder lies along its z: turned onto the obstacle frame's x."""
        onto_x = pin.utils.rotate('y', np.pi / 2.0)
        return pin.SE3(onto_x, np.asarray(self.center, dtype=float))


Obstacle = BoxObstacle | CylinderObstacle


def _check_center(name: str, center: tuple[float, float, float]) -> None:
    value = np.asarray(center, dtype=float)
    require(value.shape == (3,) and bool(np.all(np.isfinite(value))), f'{name}.center',
            f'expected 3 finite coordinates, got {center!r}')


class Distances(NamedTuple):
    """Signed distances of every monitored pair at one instant (world frame).

    :param distance: (p,) m; negative when the two shapes overlap (penetration depth).
    :param point_arm: (p, 3) witness point on the arm shape (the pair's first), world, m.
    :param point_other: (p, 3) witness point on the other shape, world, m.
    :param normal: (p, 3) unit vector from the arm shape towards the other (the direction in
        which the distance grows when the other shape moves along it).
    """

    distance: Vector
    point_arm: Matrix
    point_other: Matrix
    normal: Matrix

    @property
    def collision(self) -> bool:
        """Any pair in contact or overlapping."""
        return bool(np.any(self.distance < 0.0))

    @property
    def closest(self) -> int:
        """Index of the pair with the smallest distance."""
        return int(np.argmin(self.distance))


class CollisionScene:
    """The servicer's checked links, its base and the obstacles, with the monitored pairs.

    One scene per episode, env or node (it holds Pinocchio and coal data, like a ``pin.Data``).

    :param model: the servicer's Pinocchio model (free-flyer root), as :mod:`.model` loads it.
    :param urdf: the URDF the model came from (its ``<collision>`` elements are read).
    :param links: link names to check; each needs one ``<collision>`` cylinder.
    :param base_link: the link whose ``<collision>`` box is the base.
    :param obstacles: boxes and cylinders rigid with the obstacle frame.
    :param self_collision: monitor the non-adjacent link-link pairs.
    :raises ValueError: naming ``collision.<link>`` for a checked link without collision geometry
        or with a degenerate cylinder, ``collision.base_link`` likewise, and the obstacle's field
        for a degenerate shape.
    """

    def __init__(self, model: pin.Model, urdf: str | Path, links: Sequence[str] = ARM_LINKS_3DOF,
                 base_link: str = 'base_link', obstacles: Sequence[Obstacle] = (),
                 self_collision: bool = True) -> None:
        self.model = model
        self.data = model.createData()
        urdf_geometry = pin.buildGeomFromUrdf(model, str(urdf), pin.GeometryType.COLLISION)
        by_link = {}
        for obj in urdf_geometry.geometryObjects:
            by_link.setdefault(model.frames[obj.parentFrame].name, []).append(obj)
        self.geometry = pin.GeometryModel()
        self.link_joints: dict[str, int] = {}
        link_ids = [self._add_link(name, by_link.get(name, [])) for name in links]
        base_id = self._add_base(base_link, by_link.get(base_link, []))
        self._obstacle_ids, self._obstacle_local = [], []
        for obstacle in obstacles:
            placement = obstacle.placement()
            self._obstacle_ids.append(self.geometry.addGeometryObject(pin.GeometryObject(
                obstacle.name, 0, 0, placement, obstacle.shape())))
            self._obstacle_local.append(placement)
        base_joint = self.geometry.geometryObjects[base_id].parentJoint
        names: list[tuple[str, str]] = []
        for i, (link, gid) in enumerate(zip(links, link_ids, strict=True)):
            joint = self.link_joints[link]
            if model.parents[joint] != base_joint:
                names.append((link, base_link))
                self.geometry.addCollisionPair(pin.CollisionPair(gid, base_id))
            for oid, obstacle in zip(self._obstacle_ids, obstacles, strict=True):
                names.append((link, obstacle.name))
                self.geometry.addCollisionPair(pin.CollisionPair(gid, oid))
            later = zip(links[i + 1:], link_ids[i + 1:], strict=True) if self_collision else ()
            for other, other_id in later:
                other_joint = self.link_joints[other]
                if model.parents[other_joint] != joint and model.parents[joint] != other_joint:
                    names.append((link, other))
                    self.geometry.addCollisionPair(pin.CollisionPair(gid, other_id))
        self.pairs: tuple[tuple[str, str], ...] = tuple(names)
        self.obstacle_names: frozenset[str] = frozenset(o.name for o in obstacles)
        self.geometry_data = pin.GeometryData(self.geometry)

    def _add_link(self, name: str, objects: list) -> int:
        require(bool(objects), f'collision.{name}',
                f'link {name!r} has no <collision> element in the URDF')
        require(len(objects) == 1 and isinstance(objects[0].geometry, coal.Cylinder),
                f'collision.{name}', f'link {name!r} needs exactly one <collision> cylinder')
        obj = objects[0]
        radius, half_length = float(obj.geometry.radius), float(obj.geometry.halfLength)
        require(radius > 0.0 and half_length > 0.0, f'collision.{name}',
                f'degenerate cylinder (radius {radius} m, length {2 * half_length} m)')
        self.link_joints[name] = int(obj.parentJoint)
        return self.geometry.addGeometryObject(pin.GeometryObject(
            name, obj.parentJoint, obj.parentFrame, obj.placement,
            coal.Capsule(radius, 2.0 * half_length)))

    def _add_base(self, name: str, objects: list) -> int:
        require(len(objects) == 1 and isinstance(objects[0].geometry, coal.Box),
                'collision.base_link', f'link {name!r} needs exactly one <collision> box')
        obj = objects[0]
        require(bool(np.all(obj.geometry.halfSide > 0.0)), 'collision.base_link',
                f'degenerate box (half sides {obj.geometry.halfSide.tolist()} m)')
        return self.geometry.addGeometryObject(pin.GeometryObject(
            name, obj.parentJoint, obj.parentFrame, obj.placement, obj.geometry.clone()))

    def update(self, q: Vector, obstacle_pose: pin.SE3 | None = None) -> Distances:
        """Distances of every pair at configuration ``q`` (nq,) and obstacle frame pose (world).

        Leaves the scene's ``data`` with the joint placements and Jacobians of ``q``, which
        :meth:`point_jacobian` reads.
        """
        pin.computeJointJacobians(self.model, self.data, q)     # and the joint placements
        self._place_geometry(obstacle_pose)
        pin.computeDistances(self.geometry, self.geometry_data)
        # one pass: each read of a result through the bindings costs a few microseconds
        rows = [(r.min_distance, r.getNearestPoint1(), r.getNearestPoint2(), r.normal)
                for r in self.geometry_data.distanceResults]
        columns = zip(*rows, strict=True)
        return Distances(*(np.array(column) for column in columns))

    def closest(self, q: Vector, obstacle_pose: pin.SE3 | None = None) -> tuple[int, float]:
        """The closest pair's index and signed distance, m, as :meth:`update` finds them.

        Without the witness points: reading them back through the bindings costs ~20 times
        what coal's distances do, and a monitor needs only the smallest.
        """
        pin.forwardKinematics(self.model, self.data, q)
        self._place_geometry(obstacle_pose)
        k = pin.computeDistances(self.geometry, self.geometry_data)
        return k, float(self.geometry_data.distanceResults[k].min_distance)

    def _place_geometry(self, obstacle_pose: pin.SE3 | None) -> None:
        pin.updateGeometryPlacements(self.model, self.data, self.geometry, self.geometry_data)
        if obstacle_pose is not None:
            for gid, local in zip(self._obstacle_ids, self._obstacle_local, strict=True):
                self.geometry_data.oMg[gid] = obstacle_pose * local

    def point_jacobian(self, shape: str, point: Vector) -> Matrix:
        """(3, nv) world-frame Jacobian of the world ``point`` rigid with link ``shape``.

        Uses the kinematics of the last :meth:`update` (call it first); ``v`` is the model's
        (base twist in the base frame, then the joint rates).
        """
        joint = self.link_joints[shape]
        jacobian = pin.getJointJacobian(self.model, self.data, joint,
                                        pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        lever = point - self.data.oMi[joint].translation
        # v_point = v_joint_origin + w x lever = J_v v - [lever]x J_w v
        return jacobian[:3] - pin.skew(lever) @ jacobian[3:]

    def check_clear(self, distances: Distances, margin: float = 0.0) -> None:
        """A ValueError naming the first pair closer than ``margin`` (e.g. at episode start)."""
        for (arm, other), d in zip(self.pairs, distances.distance, strict=True):
            field = f'obstacles.{other}' if other in self.obstacle_names else 'arm_q0'
            require(d >= margin, field, f'{other} is {d:.3f} m from {arm} at the start '
                    f'(must be >= {margin} m clear of the arm)')
