"""The servicer's frame tree for TF: what ``robot_state_publisher`` computes, from Pinocchio.

Given the free-flyer configuration ``q`` this lists the transform of every link relative to its
parent link, the way ``robot_state_publisher`` does from a URDF: ``world -> base_link`` (the
free-flyer), ``base_link -> link1 -> ... -> link7`` (the revolute joints) and the fixed joints
(``link7 -> ee``), which never move and go to ``/tf_static`` once. Link names are the URDF's
(REP 105: ``base_link`` is the spacecraft body frame at its centre of mass; ``world`` is the
inertial frame, Pinocchio's ``universe``).

Notation: ``oMf`` is frame f's placement in the world, ``pMc`` child c's in its parent p. The
payload frame the model adds after a grasp (``core.model._attach_payload``) is no URDF link:
it is left out, as ``robot_state_publisher`` would not know it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .model import ServicerModel

#: The inertial frame, parent of the free-flying base (Pinocchio's ``universe``).
WORLD = 'world'


@dataclass(frozen=True)
class FrameTransform:
    """``child``'s placement in ``parent``: ``translation`` (3,) m, ``quaternion`` (4,)
    ``(x, y, z, w)``, as ``geometry_msgs/Transform`` holds it."""

    parent: str
    child: str
    translation: NDArray[np.float64]
    quaternion: NDArray[np.float64]


@dataclass(frozen=True)
class _Link:
    frame_id: int
    parent_id: int           # the parent link's frame id; 0 (universe) for the base
    fixed: bool              # attached by a fixed joint: a static transform


def _transform(parent: str, child: str, placement: pin.SE3) -> FrameTransform:
    return FrameTransform(parent, child, placement.translation.copy(),
                          pin.Quaternion(placement.rotation).coeffs().copy())


class ServicerFrames:
    """The links of one servicer model and their transforms (one per node: it owns a
    ``data``)."""

    def __init__(self, servicer: ServicerModel) -> None:
        model = servicer.model
        self._model, self._data = model, model.createData()
        self._names = [WORLD] + [frame.name for frame in model.frames][1:]
        self._links: list[_Link] = []
        for frame_id, frame in enumerate(model.frames):
            if frame.type != pin.FrameType.BODY or frame.name == 'payload':
                continue
            joint = model.frames[frame.parentFrame]      # the joint frame that moves the link
            self._links.append(_Link(frame_id, joint.parentFrame,
                                     joint.type == pin.FrameType.FIXED_JOINT))
        #: The URDF link names, root first.
        self.links = tuple(self._names[link.frame_id] for link in self._links)
        #: The root link (``base_link``), child of ``world``.
        self.root = self.links[0]

    def static_transforms(self) -> list[FrameTransform]:
        """The links on fixed joints in their parents: constant (``/tf_static``)."""
        frames = self._model.frames     # placements in the joint both links hang on
        return [_transform(self._names[link.parent_id], self._names[link.frame_id],
                           frames[link.parent_id].placement.actInv(frames[link.frame_id].placement))
                for link in self._links if link.fixed]

    def transforms(self, q: NDArray[np.float64]) -> list[FrameTransform]:
        """The moving links in their parents at ``q`` (nq,): ``world -> base_link`` and one
        per revolute joint (``/tf``)."""
        pin.framesForwardKinematics(self._model, self._data, q)
        placements = self._data.oMf
        out = []
        for link in self._links:
            if link.fixed:
                continue
            pMc = placements[link.parent_id].actInv(placements[link.frame_id])
            out.append(_transform(self._names[link.parent_id], self._names[link.frame_id],
                                  pMc))
        return out


def placement_transform(parent: str, child: str,
                        xyzquat: NDArray[np.float64]) -> FrameTransform:
    """A pose ``[x, y, z, qx, qy, qz, qw]`` (7,) as the transform of ``child`` in ``parent``
    (the target and the goal, which come as poses in ``world``)."""
    xyzquat = np.asarray(xyzquat, dtype=float)
    quaternion = xyzquat[3:7] / np.linalg.norm(xyzquat[3:7])
    return FrameTransform(parent, child, xyzquat[:3].copy(), quaternion)
