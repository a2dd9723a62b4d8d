"""What the coal distances say about a joint-rate command: the guidance side's collision scene
read at a navigation state (shared by paper 003's capture laws and the safety filter).

Notation: ``u`` the arm's joint rates (the action), ``d_k`` the signed distance of pair k (arm
shape first), ``n_k`` the unit normal from the arm shape's witness point ``a_k`` to the other's
``b_k``. ``d_k`` changes as ::

    d'_k = n_k . (v(b_k) - v(a_k)) = g_k u + drift_k
    g_k = n_k^T (J_b[:, arm] - J_a[:, arm])     (J_b = 0 for the base box and the target)
    drift_k = n_k . (v_t + w_t x (b_k - r_t))   (the target's motion; 0 for base and links)

A base twist moves a link and the base (or another link) alike, so along ``n_k`` it changes
only the link-target pairs, by ``- n_k . J_a[:, base] v_base``. How the base moves (``base``):

* ``held``: not at all (paper 003's free-flying base);
* ``measured``: at navigation's measured twist, counted in ``drift`` (the 7-DOF servicer's
  base, held by its controller while it turns with the target);
* ``reacting``: in reaction to the arm at zero momentum, ``v_base = -M_bb^-1 M_bm u`` (paper
  003's free-floating base), counted in ``g_k``: ``J_a[:, arm] - J_a[:, base] M_bb^-1 M_bm``
  (the generalised Jacobian, Umetani & Yoshida 1989), and in the ee Jacobian alike.

The target's pose and twist come from navigation's goal, rigid with the target:
``oMt = oMg * gMt`` with ``gMt`` the task's (``target_in_goal``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin
from episode_loop.core.clearance import target_in_goal, target_scene
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.nav_state import NavState
from numpy.typing import NDArray
from space_manipulator_dynamics.core.collision import CollisionScene, Distances
from spacegnc_util.core.validation import require_choice

Vector = NDArray[np.float64]
Matrix = NDArray[np.float64]

#: How a clearance geometry takes the base's motion (the module docstring).
BASE_MOTIONS = ('held', 'measured', 'reacting')


class PairRates(NamedTuple):
    """The distances at one navigation state and how the joint rates move them.

    :param distances: every pair's coal distances.
    :param gradient: (p, n) ``g_k``: d'_k per joint rate.
    :param drift: (p,) ``drift_k``: d'_k at zero joint rates, m/s.
    :param ee: (3,) ee position, world.
    :param ee_jacobian: (3, n) ee velocity per arm rate (the base's reaction included when it
        reacts).
    """

    distances: Distances
    gradient: Matrix
    drift: Vector
    ee: Vector
    ee_jacobian: Matrix


class ClearanceGeometry:
    """A collision scene (in the controller's model) read at navigation states.

    :param scene: the arm, its base and the target's shapes (obstacle frame: the target's).
    :param ee_frame: the model's end-effector frame.
    :param target_in_goal: ``gMt``, the target frame in the goal frame.
    :param base: how the base moves: ``held``, ``measured`` or ``reacting`` (the module's).
    """

    def __init__(self, scene: CollisionScene, ee_frame: str, target_in_goal: pin.SE3,
                 base: str = 'held') -> None:
        require_choice('base', base, BASE_MOTIONS)
        self.scene = scene
        self.model = scene.model
        self._ee_frame = self.model.getFrameId(ee_frame)
        self._target_in_goal = target_in_goal
        self._base = base
        self._inertia_data = self.model.createData() if base == 'reacting' else None
        self._arm = slice(6, self.model.nv)
        self._cached: tuple[float, PairRates] | None = None
        # per pair: the arm shape's joint; the other's (link-link pairs); the target's pairs
        joints = scene.link_joints
        self._arm_joint = [joints[arm] for arm, _ in scene.pairs]
        self._links = np.array([other in joints for _, other in scene.pairs])
        self._other_joint = [joints[other] for _, other in scene.pairs if other in joints]
        self._on_target = np.array([other in scene.obstacle_names for _, other in scene.pairs])

    def target_pose(self, nav: NavState) -> pin.SE3:
        """``oMt`` from navigation's goal."""
        return nav.goal * self._target_in_goal

    def forget(self) -> None:
        """Drop the cached read (benchmarks time the read itself)."""
        self._cached = None

    def at(self, nav: NavState) -> PairRates:
        """:class:`PairRates` at ``nav`` (computed once per navigation time)."""
        if self._cached is not None and self._cached[0] == nav.t:
            return self._cached[1]
        scene = self.scene
        distances = scene.update(nav.q, self.target_pose(nav))
        normal = distances.normal
        # n_k . v(a_k) per generalised velocity, every pair at once
        moved = self._point_rows(normal, self._arm_joint, distances.point_arm)
        gradient = -moved[:, self._arm]
        if self._other_joint:
            links = self._links
            gradient[links] += self._point_rows(normal[links], self._other_joint,
                                                distances.point_other[links])[:, self._arm]
        drift = np.zeros(len(scene.pairs))
        target = self._on_target
        # the target point's velocity: the goal's twist moved to b_k (rigid body)
        lever = distances.point_other[target] - nav.goal.translation
        velocity = nav.goal_twist[:3] + np.cross(nav.goal_twist[3:], lever)
        drift[target] = np.einsum('pi,pi->p', normal[target], velocity)
        # the scene's update left the joint Jacobians of nav.q in its data
        ee_jacobian = pin.getFrameJacobian(self.model, scene.data, self._ee_frame,
                                           pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3]
        ee_arm = ee_jacobian[:, self._arm]
        if self._base == 'measured':
            drift[target] -= moved[target, :6] @ nav.v[:6]
        elif self._base == 'reacting':
            reaction = self._reaction(nav.q)
            gradient[target] += moved[target, :6] @ reaction
            ee_arm = ee_arm - ee_jacobian[:, :6] @ reaction
        ee = pin.updateFramePlacement(self.model, scene.data, self._ee_frame)
        result = PairRates(distances, gradient, drift, ee.translation.copy(), ee_arm)
        self._cached = (nav.t, result)
        return result

    def _reaction(self, q: Vector) -> Matrix:
        """(6, n) ``M_bb^-1 M_bm``: minus the base twist per arm rate at zero momentum."""
        inertia = pin.crba(self.model, self._inertia_data, q)
        inertia = np.triu(inertia) + np.triu(inertia, 1).T      # crba may fill one triangle
        return np.linalg.solve(inertia[:6, :6], inertia[:6, 6:])

    def _point_rows(self, normal: Matrix, joints: list[int], points: Matrix) -> Matrix:
        """(p, nv): ``n_k . v(point_k)`` per generalised velocity, ``point_k`` rigid with joint
        ``joints[k]`` (the kinematics of the scene's last update):
        ``n . (J_v v + w x l) = n J_v v - (n x l) J_w v``, ``l`` the lever from the joint."""
        data = self.scene.data
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        jacobian = {j: pin.getJointJacobian(self.model, data, j, frame) for j in set(joints)}
        stacked = np.stack([jacobian[j] for j in joints])
        lever = points - np.stack([data.oMi[j].translation for j in joints])
        return (np.einsum('pi,pij->pj', normal, stacked[:, :3])
                - np.einsum('pi,pij->pj', np.cross(normal, lever), stacked[:, 3:]))


def target_clearance(setup: GuidanceSetup) -> ClearanceGeometry:
    """The 7-DOF servicer (guidance's model) against the target of ``setup.safety``
    (:func:`episode_loop.core.clearance.target_scene`), the base's turning counted."""
    shape = setup.safety.shape
    return ClearanceGeometry(target_scene(setup.model, shape), setup.model.ee_frame,
                             target_in_goal(shape), base='measured')
