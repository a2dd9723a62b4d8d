"""The servicer as a Pinocchio model with a free-flyer base: H, C, Jacobians and the GJM.

Conventions (Pinocchio's, wrapped once here):

* ``q = [r_b (3), quat_b (x, y, z, w), q_m (n), quat_p (4, ball-joint payload only)]``, the base
  position and attitude in the world frame (``nq = 7 + n [+ 4]``).
* ``v = [v_b (3), w_b (3), qd_m (n), w_p (3, payload only)]`` where ``(v_b, w_b)`` is the base
  twist *in the base frame* (``nv = 6 + n [+ 3]``). Paper 001 eq. (3) writes the base twist in
  the inertial frame; the two differ by a rotation, and H and C below are those of this ``v``.
* Generalized forces ``tau = [f_b, m_b, tau_m, ...]``: force and torque on the base at its
  frame origin (the base centre of mass in the shipped URDFs), in the base frame.
* End-effector twists and Jacobians are ``LOCAL_WORLD_ALIGNED``: the linear velocity of the ee
  origin and the angular velocity, both in world axes, as in paper 001 eq. (2).
* Gravity is zero: Pinocchio's default of 9.81 m/s^2 would make a free-floating base fall.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray
from spacegnc_util.core.validation import finite_vector, require

from .config import ServicerConfig, resolve_urdf

Vector = NDArray[np.float64]
Matrix = NDArray[np.float64]


@dataclass(frozen=True)
class StateLayout:
    """Where each part of the servicer lives in ``q`` and ``v``."""

    n_arm: int
    arm_q: slice
    arm_v: slice
    payload_q: slice | None
    payload_v: slice | None


def load_urdf_model(config: ServicerConfig) -> pin.Model:
    """Parse the URDF with a free-flyer root, zero gravity, and the payload attached.

    :raises ValueError: naming ``servicer.urdf`` (missing or malformed file, non-positive mass
        or inertia, unsupported joint) or ``servicer.ee_frame`` (frame absent).
    """
    path = resolve_urdf(config.urdf)
    require(path.is_file(), 'servicer.urdf', f'file not found: {path}')
    try:
        model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as exc:
        raise ValueError(f'servicer.urdf: cannot parse {path}: {exc}') from None
    _check_model(model, path)
    require(model.existFrame(config.ee_frame), 'servicer.ee_frame',
            f'no frame {config.ee_frame!r} in {path}')
    model.gravity = pin.Motion.Zero()
    model.armature[6:] = config.joint_armature
    _attach_payload(model, config)
    return model


def _check_model(model: pin.Model, path: object) -> None:
    require(model.njoints > 2, 'servicer.urdf', f'{path} has no arm joints')
    for joint_id in range(2, model.njoints):
        joint = model.joints[joint_id]
        require(joint.nq == 1 and joint.nv == 1, 'servicer.urdf',
                f'joint {model.names[joint_id]!r} ({joint.shortname()}) is not a 1-DOF '
                'revolute or prismatic joint')
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        name = model.names[joint_id]
        require(np.isfinite(inertia.mass) and inertia.mass > 0.0, 'servicer.urdf',
                f'body moved by {name!r} has mass {inertia.mass} (must be > 0)')
        eigenvalues = np.linalg.eigvalsh(inertia.inertia)
        require(bool(np.all(np.isfinite(eigenvalues))) and eigenvalues.min() > 0.0,
                'servicer.urdf', f'body moved by {name!r} has a non positive-definite inertia')


def _attach_payload(model: pin.Model, config: ServicerConfig) -> None:
    payload = config.payload
    if payload.kind == 'none':
        return
    ee_id = model.getFrameId(config.ee_frame)
    ee = model.frames[ee_id]
    inertia = pin.Inertia(payload.mass, np.array(payload.com, dtype=float),
                          np.diag(np.array(payload.inertia, dtype=float)))
    if payload.kind == 'rigid':
        model.appendBodyToJoint(ee.parentJoint, inertia, ee.placement)
        model.addBodyFrame('payload', ee.parentJoint, ee.placement, ee_id)
    else:
        joint_id = model.addJoint(ee.parentJoint, pin.JointModelSpherical(), ee.placement,
                                  'payload_joint')
        model.appendBodyToJoint(joint_id, inertia, pin.SE3.Identity())
        joint_frame = model.addJointFrame(joint_id, ee_id)
        model.addBodyFrame('payload', joint_id, pin.SE3.Identity(), joint_frame)


class ServicerModel:
    """One servicer model and its Pinocchio ``data`` (one per node, env instance or worker).

    Every method recomputes what it needs from ``q`` (and ``v``): no hidden state between calls.
    """

    def __init__(self, config: ServicerConfig | None = None) -> None:
        self.config = config or ServicerConfig()
        self.model = load_urdf_model(self.config)
        self.data = self.model.createData()
        self.ee_frame_id = self.model.getFrameId(self.config.ee_frame)
        has_ball = self.config.payload.kind == 'spherical'
        n_arm = self.model.nv - 6 - (3 if has_ball else 0)
        self.layout = StateLayout(
            n_arm=n_arm,
            arm_q=slice(7, 7 + n_arm),
            arm_v=slice(6, 6 + n_arm),
            payload_q=slice(7 + n_arm, 11 + n_arm) if has_ball else None,
            payload_v=slice(6 + n_arm, 9 + n_arm) if has_ball else None,
        )
        self.joint_names = tuple(self.model.names[2:2 + n_arm])
        self.effort_limits = np.array(self.model.effortLimit[self.layout.arm_v])
        self.total_mass = float(pin.computeTotalMass(self.model))
        self._strict_lower = np.tri(self.model.nv, k=-1, dtype=bool)

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    def configuration(self, base_position: ArrayLike = (0.0, 0.0, 0.0),
                      base_quaternion: ArrayLike = (0.0, 0.0, 0.0, 1.0),
                      joints: ArrayLike | None = None) -> Vector:
        """Assemble ``q`` (payload ball joint at rest). Quaternion ``(x, y, z, w)``, normalised."""
        q = pin.neutral(self.model)
        q[0:3] = finite_vector('base_position', base_position, 3)
        quat = finite_vector('base_quaternion', base_quaternion, 4)
        norm = float(np.linalg.norm(quat))
        require(norm > 1e-9, 'base_quaternion', 'must not be zero')
        q[3:7] = quat / norm
        if joints is not None:
            q[self.layout.arm_q] = finite_vector('joints', joints, self.layout.n_arm)
        return q

    def check_state(self, q: ArrayLike, v: ArrayLike) -> tuple[Vector, Vector]:
        """Return ``(q, v)`` as float arrays of the right sizes, all finite, or raise."""
        return finite_vector('q', q, self.nq), finite_vector('v', v, self.nv)

    # --- dynamics: H(q) qdd + C(q, qd) qd = tau (paper 001 eq. (4)) -------------------------
    def mass_matrix(self, q: Vector) -> Matrix:
        """Generalized inertia matrix H(q) (GIM), (nv, nv), by CRBA."""
        return self._symmetric(pin.crba(self.model, self.data, q))

    def coriolis_matrix(self, q: Vector, v: Vector) -> Matrix:
        """Convective inertia matrix C(q, v) (CIM), (nv, nv): Hdot - 2C is skew-symmetric."""
        return pin.computeCoriolisMatrix(self.model, self.data, q, v).copy()

    def inverse_dynamics(self, q: Vector, v: Vector, a: Vector) -> Vector:
        """tau = H(q) a + C(q, v) v, by RNEA (one pass; no matrix is formed)."""
        return pin.rnea(self.model, self.data, q, v, a)

    def forward_dynamics(self, q: Vector, v: Vector, tau: Vector) -> Vector:
        """qdd = H^-1 (tau - C v), by ABA."""
        return pin.aba(self.model, self.data, q, v, tau)

    def inverse_mass_matrix(self, q: Vector) -> Matrix:
        """H(q)^-1, (nv, nv)."""
        return self._symmetric(pin.computeMinverse(self.model, self.data, q))

    def _symmetric(self, upper: Matrix) -> Matrix:
        """Mirror the upper triangle, the only one Pinocchio fills, onto the lower one, in place
        (``upper`` is the call's own copy): ~1 us against ~10 us for two ``np.triu``."""
        np.copyto(upper, upper.T, where=self._strict_lower)
        return upper

    # --- kinematics ------------------------------------------------------------------------
    def ee_placement(self, q: Vector) -> pin.SE3:
        """World pose of the end-effector frame (``oMee``)."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.ee_frame_id).copy()

    def payload_rotation(self, q: Vector) -> Matrix | None:
        """``eeRp`` (3, 3), the ball-jointed payload's rotation in the ee frame (``None``
        without a ball joint: a welded payload turns with the ee)."""
        if self.layout.payload_q is None:
            return None
        return pin.Quaternion(q[self.layout.payload_q]).toRotationMatrix()

    def ee_jacobian(self, q: Vector) -> Matrix:
        """J_E (6, nv): ``[v_ee; w_ee] = J_E v`` in world axes (paper 001 eq. (2))."""
        return pin.computeFrameJacobian(self.model, self.data, q, self.ee_frame_id,
                                        pin.LOCAL_WORLD_ALIGNED).copy()

    def ee_twist(self, q: Vector, v: Vector) -> Vector:
        """``[v_ee; w_ee]`` (6,) in world axes."""
        return self.ee_jacobian(q) @ v

    def generalized_jacobian(self, q: Vector) -> Matrix:
        """Generalized Jacobian Matrix (6, n_arm) of the free-floating servicer.

        With the base unactuated and zero momentum, ``H_b v_b + H_bm qd_m = 0``, so the ee twist
        is ``(J_m - J_b H_b^-1 H_bm) qd_m`` (Umetani & Yoshida). A ball-jointed payload is taken
        at rest in its joint, i.e. as part of the last link.
        """
        jac = self.ee_jacobian(q)
        inertia = self.mass_matrix(q)
        arm = self.layout.arm_v
        coupling = np.linalg.solve(inertia[:6, :6], inertia[:6, arm])
        return jac[:, arm] - jac[:, :6] @ coupling

    def gjm_singular_values(self, q: Vector) -> Vector:
        """Singular values of the GJM, descending (6,) (m/rad for the first 3 rows' scale)."""
        return np.linalg.svd(self.generalized_jacobian(q), compute_uv=False)

    # --- invariants ------------------------------------------------------------------------
    def momentum(self, q: Vector, v: Vector) -> tuple[Vector, Vector]:
        """Linear momentum and angular momentum about the world origin, world axes."""
        hg = pin.computeCentroidalMomentum(self.model, self.data, q, v)
        com = self.data.com[0]
        return hg.linear.copy(), hg.angular + np.cross(com, hg.linear)

    def kinetic_energy(self, q: Vector, v: Vector) -> float:
        """Kinetic energy ``v^T H v / 2``, J, rotor (armature) energy included."""
        return 0.5 * float(v @ self.mass_matrix(q) @ v)
