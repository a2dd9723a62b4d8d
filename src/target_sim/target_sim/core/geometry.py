"""Target geometry and inertia: a short solid cylinder with two thin solar panels.

The target of papers 000 and 001 ("a cylinder with two solar panels", 20 kg nominal, paper 001
section 4; radius swept over 0.5-1.5 m in paper 000's robustness analysis).

Target frame ``t`` (origin at the centre of mass, which is the cylinder centre because the two
panels are symmetric)::

    x  cylinder symmetry axis; the face at x = -h/2 faces the servicer (the grasp face)
    y  panel axis: panel +y spans y in [r, r + s], panel -y spans y in [-r - s, -r]
    z  completes the right-handed frame; panels span z in [-w/2, w/2], both lie in x = 0

Notation: ``r`` radius, ``h`` height, ``m`` total mass, ``f`` panel mass fraction,
``m_c = (1 - f) m`` cylinder mass, ``m_p = f m / 2`` mass of one panel, ``s`` panel span (radial
length), ``w`` panel width (along z), ``d = r + s/2`` distance of a panel centroid from x.

Inertia about the centre of mass, target axes (panels are thin plates, thickness neglected)::

    solid cylinder      Ixx = m_c r^2 / 2          Iyy = Izz = m_c (3 r^2 + h^2) / 12
    one panel (centroid) Ixx = m_p (s^2 + w^2) / 12  Iyy = m_p w^2 / 12   Izz = m_p s^2 / 12
    parallel axis        a shift d along y adds m_p d^2 to Ixx and Izz (not Iyy)

The two panels' products of inertia cancel, so the total is diagonal. x is the major axis when
``h < sqrt(3) r``: the cylinder contributes ``m_c (r^2/2 - (3 r^2 + h^2)/12) > 0`` to
``Ixx - Izz`` and ``Ixx - Iyy``, and a panel adds ``m_p w^2 / 12 >= 0`` to the first and
``m_p (s^2/12 + d^2) > 0`` to the second. For the defaults ``Ixx > Izz > Iyy``: the intermediate
axis is z, the minor axis y (the panels carry mass far out along y, which resists rotation about
x and z, not about y).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from space_manipulator_dynamics.core.collision import BoxObstacle, CylinderObstacle
from spacegnc_util.core.validation import require, require_positive

Matrix = NDArray[np.float64]

#: ``h / r`` at which the cylinder's axial and transverse moments are equal.
SQRT3 = float(np.sqrt(3.0))


@dataclass(frozen=True)
class TargetGeometry:
    """Cylinder + two panels; SI units, see the module docstring for the frame.

    :param radius: cylinder radius, m (nominal; paper 000 sweeps 0.5-1.5 m around it).
    :param height: cylinder length along x, m; must be < sqrt(3) * radius.
    :param mass: total mass, kg (paper 001: 20 kg nominal, 10-200 kg randomised).
    :param panel_mass_fraction: share of ``mass`` in both panels together, in [0, 1).
    :param panel_span: radial length of each panel from the cylinder side, m.
    :param panel_width: panel size along z, m.
    """

    radius: float = 1.0
    height: float = 0.5
    mass: float = 20.0
    panel_mass_fraction: float = 0.2
    panel_span: float = 1.5
    panel_width: float = 0.6

    def __post_init__(self) -> None:
        require_positive('geometry.radius', self.radius)
        require_positive('geometry.height', self.height)
        require_positive('geometry.mass', self.mass)
        fraction = self.panel_mass_fraction
        require(bool(np.isfinite(fraction)) and 0.0 <= fraction < 1.0,
                'geometry.panel_mass_fraction', f'must be in [0, 1), got {fraction!r}')
        require_positive('geometry.panel_span', self.panel_span)
        require_positive('geometry.panel_width', self.panel_width)
        require(self.height < SQRT3 * self.radius, 'geometry.height',
                f'must be < sqrt(3) * radius = {SQRT3 * self.radius:.6g} m so that the '
                f'cylinder axis x is the major inertia axis (the target spins about it), '
                f'got {self.height!r}')

    @property
    def cylinder_mass(self) -> float:
        """``m_c = (1 - f) m``, kg."""
        return (1.0 - self.panel_mass_fraction) * self.mass

    @property
    def panel_mass(self) -> float:
        """Mass of one panel, ``m_p = f m / 2``, kg."""
        return 0.5 * self.panel_mass_fraction * self.mass

    @property
    def panel_offset(self) -> float:
        """``d = r + s / 2``: |y| of each panel centroid, m."""
        return self.radius + 0.5 * self.panel_span

    @property
    def inertia(self) -> Matrix:
        """(3, 3) inertia about the centre of mass in target axes, kg m^2 (diagonal)."""
        r, h, s, w = self.radius, self.height, self.panel_span, self.panel_width
        m_c, m_p, d = self.cylinder_mass, self.panel_mass, self.panel_offset
        cylinder = np.array((0.5 * m_c * r**2,
                             m_c * (3.0 * r**2 + h**2) / 12.0,
                             m_c * (3.0 * r**2 + h**2) / 12.0))
        # One plate about its centroid, then the parallel-axis shift d along y (x and z only).
        panel = np.array((m_p * (s**2 + w**2) / 12.0 + m_p * d**2,
                          m_p * w**2 / 12.0,
                          m_p * s**2 / 12.0 + m_p * d**2))
        return np.diag(cylinder + 2.0 * panel)

    @property
    def major_axis(self) -> int:
        """Index of the major inertia axis in target axes: always 0 (x), by validation."""
        return 0

    @property
    def face_offset(self) -> float:
        """x of the servicer-facing face in the target frame, ``-h / 2``, m."""
        return -0.5 * self.height


#: m, the solar panels' thickness as collision geometry (their inertia neglects it).
PANEL_THICKNESS = 0.02


def target_obstacles(geometry: TargetGeometry, panel_thickness: float = PANEL_THICKNESS
                     ) -> tuple[CylinderObstacle, BoxObstacle, BoxObstacle]:
    """The target as collision shapes in its frame: the body and the two panels (issue 15's
    obstacles for the 7-DOF servicer)."""
    require_positive('panel_thickness', panel_thickness)
    g = geometry
    panel = (panel_thickness, g.panel_span, g.panel_width)
    return (CylinderObstacle('body', g.radius, g.height),
            BoxObstacle('panel_pos_y', panel, (0.0, g.panel_offset, 0.0)),
            BoxObstacle('panel_neg_y', panel, (0.0, -g.panel_offset, 0.0)))
