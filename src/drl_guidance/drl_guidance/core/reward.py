"""The papers' artificial-potential-field reward (paper 001 eq. (9)-(11), paper 002 eq. (6)-(8)).

Potential of the ee errors, and the reward of one guidance step::

    U_k = -r~ + 10 / (1 + r~_ax) + 10 / (1 + r~_tx) + 10 / (1 + theta~)
    dU  = U_k - U_{k-1}
    R_k = dU (dU >= 0),  1.5 dU (dU < 0)  + 0.01 inside all thresholds, -1/200 outside

**Units: SI, metres and radians** (``PoseErrors`` as they come). The papers do not state them;
SI is the choice that keeps every term of the reward informative. Over a DLS-closed episode of
paper 000's randomisation (initial errors ~1 m, ~18 deg), per 0.3 s step:

- m, rad: ``U`` spans ~10 (19.7 at the start, 30 at the goal); ``dU`` is ~0.1-0.25 per step while
  far, ~0.01 at 1 cm. The near-linear ``10 / (1 + x) ~ 10 - 10 x`` gives every error a slope
  of about 10 per m (per rad), so position and attitude pull alike (5 cm ~ 5 deg = 0.087 rad)
  from far to near. The time penalty over a 420 s episode (1400 steps x 1/200 = 7) and the
  inside bonus (0.01 a step) are on the scale of the shaping, as their sizes in the papers
  suggest.
- cm, deg: ``U`` spans ~124 (-95 at the start), the linear ``-r`` term dominates far from the
  goal (the hyperbolic terms are flat there: an 18 deg error is worth 10/19), so the attitude
  barely counts until the ee is close, ``dU`` is ~2-3 per step, and the +0.01 / -1/200 terms
  are noise against it (a 1 mm jitter near the goal costs more than a step's bonus).
"""

from __future__ import annotations

from episode_loop.core.pose_errors import PoseErrors

#: Weight of each hyperbolic term of the potential.
APF_GAIN = 10.0
#: Factor on a decrease of the potential (discourages moving along equipotentials).
DECREASE_FACTOR = 1.5
#: Reward each step that ends inside all thresholds.
INSIDE_BONUS = 0.01
#: Penalty each step that ends outside (time minimisation).
OUTSIDE_PENALTY = 1.0 / 200.0


def apf_potential(errors: PoseErrors) -> float:
    """``U`` of eq. (9): position errors in metres, attitude in radians."""
    return (-errors.position + APF_GAIN / (1.0 + errors.along)
            + APF_GAIN / (1.0 + errors.across) + APF_GAIN / (1.0 + errors.attitude))


def apf_reward(u_prev: float, u_now: float, inside: bool) -> dict[str, float]:
    """The terms of eq. (10)-(11) and the sparse ones, for ``info['reward_terms']``.

    The reward is the sum of the values: ``potential`` (``dU``, times 1.5 when negative),
    ``inside_bonus`` (+0.01 or 0) and ``time_penalty`` (-1/200 or 0).
    """
    change = u_now - u_prev
    return {
        'potential': change if change >= 0.0 else DECREASE_FACTOR * change,
        'inside_bonus': INSIDE_BONUS if inside else 0.0,
        'time_penalty': 0.0 if inside else -OUTSIDE_PENALTY,
    }
