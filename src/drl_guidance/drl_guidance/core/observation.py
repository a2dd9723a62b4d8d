"""The learned guidance's observation (paper 001 eq. (7), paper 002 eq. (4)), one function.

``build_observation`` is the one map from a navigation estimate to the policy input: the
Gymnasium env calls it every step and the guidance node will call it on the same
:class:`NavState`, so training and deployment see the same numbers (no normaliser kept outside).

Layout, (33,) float32, every entry divided by its scale so that typical magnitudes are O(1)
(``R_b`` the base rotation, ``r``/``R`` positions/rotations in the world, ``g`` the goal,
``ee`` the end effector, twists ``[v; w]`` in world axes):

============== ======= ======= ================= =================================================
name           slice   unit    scale             value
============== ======= ======= ================= =================================================
joint_offsets  0:7     rad     0.5               ``q_m - q_m0`` (not wrapped)
joint_rates    7:14    rad/s   max_joint_rate    ``qd_m`` (measured)
position_error 14:17   m       0.5               ``R_b^T (r_g - r_ee)``
attitude_error 17:20   rad     0.5               ``R_b^T log3(R_g R_ee^T)`` (rotation vector)
velocity_error 20:23   m/s     0.1               ``R_b^T (v_g - v_ee)``
angular_error  23:26   rad/s   0.1               ``R_b^T (w_g - w_ee)``
last_rates     26:33   rad/s   max_joint_rate    the desired joint rates last commanded
============== ======= ======= ================= =================================================

Choices the papers leave open:

- Joint angles enter as offsets from the papers' initial configuration ``Q_M0_DEG`` (angles,
  as the papers use, rather than sin/cos pairs), an offset of 0.5 rad (~29 deg) reading 1, and
  **not wrapped**: the roll joints are continuous, and when the target turns relative to the
  base (``omega_err``) the wrist roll follows it, 216 deg over 420 s at 0.5 deg/s under the
  classical baseline, so a wrapped angle would jump by 2 pi mid-episode.
- The velocity errors are of the ee relative to the goal's own motion (zero when the ee moves
  with the goal), world differences expressed in base axes like the pose errors.
- The last desired rates (not in the papers' 26 entries) make the rate integrator's state
  visible: the controller tracks a segment built from them, so the joint rates lag them.
- Rates are scaled by the action bound, so a saturated action reads +-1.

Failure context (paper 002's first future-work item, ``failure_context=True``): seven more
entries, ``failed_joint`` 33:40, the one-hot of the joints the plant's health reports locked
(``NavState.failed_joints``; all zeros when healthy), so a policy can know which joint it lost.
A policy file says which layout it was trained on (``meta.observation_layout``).
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from episode_loop.core.nav_state import NavState
from episode_loop.tasks.motion_sync import Q_M0_DEG
from numpy.typing import ArrayLike, NDArray
from space_manipulator_dynamics.core.model import ServicerModel

#: The nominal joint angles the joint entries are offsets from, rad.
Q_M0 = np.deg2rad(np.asarray(Q_M0_DEG))

#: Default joint-rate bound, rad/s (``DlsConfig.max_joint_rate``): the scale of the rate entries.
MAX_JOINT_RATE = 0.06


class ObservationField(NamedTuple):
    """One block of the observation: ``obs[index] = value / scale``."""

    name: str
    index: slice
    unit: str
    scale: float            # for the rate blocks: the default of ``max_joint_rate``
    rate_scaled: bool       # True: the scale is the ``max_joint_rate`` in use


#: The observation's blocks, in order (see the module docstring).
OBSERVATION_LAYOUT: tuple[ObservationField, ...] = (
    ObservationField('joint_offsets', slice(0, 7), 'rad', 0.5, False),
    ObservationField('joint_rates', slice(7, 14), 'rad/s', MAX_JOINT_RATE, True),
    ObservationField('position_error', slice(14, 17), 'm', 0.5, False),
    ObservationField('attitude_error', slice(17, 20), 'rad', 0.5, False),
    ObservationField('velocity_error', slice(20, 23), 'm/s', 0.1, False),
    ObservationField('angular_error', slice(23, 26), 'rad/s', 0.1, False),
    ObservationField('last_rates', slice(26, 33), 'rad/s', MAX_JOINT_RATE, True),
)

#: Length of the observation vector.
OBSERVATION_SIZE = OBSERVATION_LAYOUT[-1].index.stop

#: The failure context appended by ``failure_context=True``: one entry per arm joint.
FAILURE_FIELD = ObservationField('failed_joint', slice(OBSERVATION_SIZE, OBSERVATION_SIZE + 7),
                                 '1', 1.0, False)


def observation_layout(failure_context: bool = False) -> tuple[ObservationField, ...]:
    """The blocks of the observation, with or without the failure context."""
    return (*OBSERVATION_LAYOUT, FAILURE_FIELD) if failure_context else OBSERVATION_LAYOUT


def observation_size(failure_context: bool = False) -> int:
    return observation_layout(failure_context)[-1].index.stop


@functools.lru_cache(maxsize=8)
def observation_scales(max_joint_rate: float = MAX_JOINT_RATE,
                       failure_context: bool = False) -> NDArray[np.float64]:
    """The (33,) (or (40,)) divisors of :func:`build_observation` for a joint-rate bound.

    Cached (one bound per env, every step asks): the array is read-only.
    """
    scales = np.empty(observation_size(failure_context))
    for block in observation_layout(failure_context):
        scales[block.index] = max_joint_rate if block.rate_scaled else block.scale
    scales.flags.writeable = False
    return scales


def raw_observation(nav: NavState, servicer: ServicerModel,
                    last_rates: ArrayLike) -> NDArray[np.float64]:
    """The (33,) observation in its units (unscaled), float64; see ``OBSERVATION_LAYOUT``."""
    layout = servicer.layout
    q = nav.q[:servicer.nq]
    v = nav.v[:servicer.nv]
    rotation_t = nav.base_rotation.T
    ee = servicer.ee_placement(q)
    ee_twist = servicer.ee_twist(q, v)
    twist_error = np.asarray(nav.goal_twist, dtype=float) - ee_twist
    last = np.asarray(last_rates, dtype=float).reshape(-1)
    if last.size != layout.n_arm:
        raise ValueError(f'last_rates: expected {layout.n_arm} values, got {last.size}')
    # R_b^T on the four 3-vector blocks at once: (3, 3) . (3, 4)
    in_base = rotation_t.dot(np.column_stack((
        nav.goal.translation - ee.translation,
        pin.log3(nav.goal.rotation.dot(ee.rotation.T)),
        twist_error[:3],
        twist_error[3:],
    )))
    return np.concatenate((q[layout.arm_q] - Q_M0, v[layout.arm_v], in_base.T.ravel(), last))


def failure_one_hot(failed_joints: tuple[int, ...], n_joints: int = 7) -> NDArray[np.float64]:
    """(n,) 1 at each locked joint (1-based), 0 elsewhere; a joint the arm lacks is an error."""
    one_hot = np.zeros(n_joints)
    for joint in failed_joints:
        if not 1 <= joint <= n_joints:
            raise ValueError(f'failed_joints: joint {joint} does not exist (arm has {n_joints})')
        one_hot[joint - 1] = 1.0
    return one_hot


def build_observation(nav: NavState, servicer: ServicerModel, last_rates: ArrayLike, *,
                      max_joint_rate: float = MAX_JOINT_RATE,
                      failure_context: bool = False) -> NDArray[np.float32]:
    """The policy's (33,) float32 observation of ``nav``; layout in ``OBSERVATION_LAYOUT``.

    :param nav: navigation estimate (the env's, or the guidance node's).
    :param servicer: the guidance's kinematic model (its arm must have 7 joints).
    :param last_rates: (7,) the desired joint rates commanded last, rad/s.
    :param max_joint_rate: rad/s, the action bound, the scale of the rate entries.
    :param failure_context: append the (7,) one-hot of ``nav.failed_joints`` (40 entries).
    """
    raw = raw_observation(nav, servicer, last_rates)
    if failure_context:
        raw = np.concatenate((raw, failure_one_hot(nav.failed_joints)))
    return (raw / observation_scales(max_joint_rate, failure_context)).astype(np.float32)
