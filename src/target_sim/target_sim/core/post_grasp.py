"""Desired post-grasp pose of the captured target (paper 001 section 4).

Paper 001: "the desired pose is sampled from a uniform distribution for both position and
orientation. The position is randomly selected inside a sphere with d = 50 cm, starting from a
nominal distance of 5 m from the space manipulator platform. The orientation instead is selected
inside a cone with an aperture angle of 30 deg." The paper does not say which axis the cone is
about nor what happens to the roll about it; the choice made here:

* position: uniform in the volume of the ball of diameter ``d`` about the nominal position,
  ``p = p_nom + (d/2) u^(1/3) n`` with ``u ~ U(0, 1)`` and ``n`` uniform on the unit sphere;
* attitude: the desired x axis (the target's symmetry axis) is uniform on the spherical cap of
  half-angle ``a = aperture / 2`` about the nominal x axis: ``cos(theta) ~ U(cos a, 1)`` (equal
  cap areas for equal steps in ``cos(theta)``), azimuth ``phi ~ U(0, 2 pi)``;
* zero roll: the attitude is the nominal one followed by the *minimal* rotation taking the
  nominal x axis to the sampled one, an angle ``theta`` about ``n_perp = (0, -sin phi, cos phi)``
  (nominal axes, perpendicular to x). So ``log3(R_nom^T R)`` has no x component.

Notation: ``oMd`` is the desired pose (world), ``oMn`` the nominal one, ``R = R_nom R_min``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from spacegnc_util.core.validation import require, require_non_negative

#: Paper 001: the desired position is inside a sphere of diameter 50 cm, m.
DEFAULT_SPHERE_DIAMETER = 0.5
#: Paper 001: the desired orientation is inside a cone of aperture 30 deg (half-angle 15 deg).
DEFAULT_CONE_APERTURE_DEG = 30.0


def sample_post_grasp_pose(nominal: pin.SE3, rng: np.random.Generator,
                           sphere_diameter: float = DEFAULT_SPHERE_DIAMETER,
                           cone_aperture_deg: float = DEFAULT_CONE_APERTURE_DEG) -> pin.SE3:
    """A desired target pose ``oMd`` uniform in the ball and cone around ``nominal``.

    :param nominal: ``oMn``, the nominal desired pose (paper 001: 5 m from the platform).
    :param rng: the caller's generator (STYLE principle 4); draws 3 normals, 3 uniforms.
    :param sphere_diameter: diameter of the position ball, m (>= 0).
    :param cone_aperture_deg: full aperture of the x-axis cone, deg, in [0, 360]
        (the half-angle is at most 180 deg, which is the whole sphere of directions).
    """
    require(isinstance(nominal, pin.SE3), 'nominal', 'must be a pinocchio.SE3')
    require(isinstance(rng, np.random.Generator), 'rng', 'must be a numpy.random.Generator')
    require_non_negative('sphere_diameter', sphere_diameter)
    aperture = cone_aperture_deg
    require(bool(np.isfinite(aperture)) and 0.0 <= aperture <= 360.0, 'cone_aperture_deg',
            f'must be in [0, 360] deg, got {aperture!r}')

    # Position: isotropic direction from normalised Gaussians, radius from the volume CDF.
    direction = rng.standard_normal(3)
    direction /= np.linalg.norm(direction)
    u_radius, u_cos, u_phi = rng.random(3)
    offset = 0.5 * sphere_diameter * np.cbrt(u_radius) * direction

    # Attitude: theta from the cap-area CDF, then the minimal (zero-roll) rotation.
    half_angle = 0.5 * np.deg2rad(aperture)
    cos_theta = 1.0 - u_cos * (1.0 - np.cos(half_angle))
    theta = float(np.arccos(np.clip(cos_theta, -1.0, 1.0)))
    phi = 2.0 * np.pi * u_phi
    rotation_min = pin.exp3(theta * np.array((0.0, -np.sin(phi), np.cos(phi))))
    return pin.SE3(nominal.rotation @ rotation_min, nominal.translation + offset)
