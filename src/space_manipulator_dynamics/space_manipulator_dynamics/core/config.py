"""Configuration of the servicer model: which URDF, which base mode, which payload.

Frozen dataclasses validated in ``__post_init__`` (STYLE.md principle 3): nodes, training,
campaigns and tests all build these, and a bad value fails here with the field named.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
from spacegnc_util.core.validation import (
    require,
    require_choice,
    require_non_negative,
    require_positive,
)

#: Models shipped in the package (``urdf/<name>.urdf``).
SHIPPED_MODELS = ('servicer_7dof', 'servicer_3dof')
BASE_MODES = ('free_flying', 'free_floating')
PAYLOAD_KINDS = ('none', 'rigid', 'spherical')


def resolve_urdf(name_or_path: str) -> Path:
    """A shipped model name (``servicer_7dof``) or a path to a ``.urdf`` file."""
    if name_or_path in SHIPPED_MODELS:
        return Path(str(resources.files(__package__.rsplit('.', 1)[0]) / 'urdf')) / (
            name_or_path + '.urdf')
    return Path(name_or_path)


@dataclass(frozen=True)
class PayloadConfig:
    """A body held at the end effector (paper 001 section 4.2).

    :param kind: ``none``; ``rigid`` (fixed joint: the body is welded to the last link); or
        ``spherical`` (a passive ball joint at the ee frame with a torsional spring-damper).
    :param mass: kg.
    :param inertia: principal moments (kg m^2) about the payload centre of mass, in axes aligned
        with the ee frame when the ball joint is at rest.
    :param com: payload centre of mass in the ee frame, m.
    :param stiffness: ball-joint torsional stiffness, N m/rad (``spherical`` only).
    :param damping: ball-joint torsional damping, N m s/rad (``spherical`` only).
    """

    kind: str = 'none'
    mass: float = 20.0
    inertia: tuple[float, float, float] = (2.0, 1.0, 1.0)
    com: tuple[float, float, float] = (0.5, 0.0, 0.0)
    stiffness: float = 20.0
    damping: float = 10.0

    def __post_init__(self) -> None:
        require_choice('payload.kind', self.kind, PAYLOAD_KINDS)
        require_positive('payload.mass', self.mass)
        require(len(self.inertia) == 3, 'payload.inertia', 'expected 3 principal moments')
        for i, moment in enumerate(self.inertia):
            require_positive(f'payload.inertia[{i}]', moment)
        ixx, iyy, izz = self.inertia
        require(ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy, 'payload.inertia',
                f'principal moments {self.inertia} violate the triangle inequality')
        require(len(self.com) == 3 and bool(np.all(np.isfinite(self.com))), 'payload.com',
                'expected 3 finite coordinates')
        require_non_negative('payload.stiffness', self.stiffness)
        require_non_negative('payload.damping', self.damping)


@dataclass(frozen=True)
class ServicerConfig:
    """Which servicer to build and how its base behaves.

    :param urdf: a shipped model (``servicer_7dof``, ``servicer_3dof``) or a ``.urdf`` path.
    :param mode: ``free_flying`` (base force and torque applied) or ``free_floating``
        (base unactuated: whatever base wrench is commanded is not applied).
    :param ee_frame: name of the end-effector frame in the URDF.
    :param joint_armature: reflected rotor inertia of each arm joint, kg m^2 (Pinocchio's
        ``armature``). A geared joint's rotor adds ``ratio^2 I_rotor`` (~0.1-1 kg m^2 for space
        arm joints); without it the light wrist links (roll inertia ~7e-3 kg m^2) make a
        ball-jointed payload's damper numerically stiff at a 100 Hz step.
    :param payload: the body held at the end effector.
    """

    urdf: str = 'servicer_7dof'
    mode: str = 'free_flying'
    ee_frame: str = 'ee'
    joint_armature: float = 0.1
    payload: PayloadConfig = field(default_factory=PayloadConfig)

    def __post_init__(self) -> None:
        require(bool(self.urdf), 'servicer.urdf', 'must name a shipped model or a file')
        require_choice('servicer.mode', self.mode, BASE_MODES)
        require(bool(self.ee_frame), 'servicer.ee_frame', 'must not be empty')
        require_non_negative('servicer.joint_armature', self.joint_armature)
