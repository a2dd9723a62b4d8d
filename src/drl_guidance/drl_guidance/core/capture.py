"""Guidance for paper 003's capture: the classical resolved-rate law with a repulsive term on
the coal distances (:mod:`.pair_rates`), and the capture scene it and the safety filter
(:mod:`.safety_filter`) read.

The base is held (free flying) or reacts to the arm at zero momentum (free floating: the
generalised Jacobian, :mod:`.pair_rates`). The goal is the grasp point rigid with the target, with
the target's axes (standoff 0), so ``oMt = oMg * (I, -grasp_t)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from episode_loop.core.nav_state import NavState
from episode_loop.tasks.capture import CaptureScenario, collision_scene
from numpy.typing import NDArray
from spacegnc_util.core.validation import require_non_negative, require_positive

from .pair_rates import ClearanceGeometry

Vector = NDArray[np.float64]


class CaptureGeometry(ClearanceGeometry):
    """The capture scenario's scene in the controller's model (``ctc.model``).

    :param scenario: gives the target's boxes and the grasp point in the target frame.
    """

    def __init__(self, scenario: CaptureScenario) -> None:
        super().__init__(collision_scene(scenario, scenario.ctc.model),
                         scenario.ctc.model.ee_frame,
                         pin.SE3(np.eye(3), -scenario.grasp_in_target),
                         'reacting' if scenario.base_mode == 'free_floating' else 'held')


@dataclass(frozen=True)
class ResolvedRateConfig:
    """The classical capture law (resolved rate + repulsion); numbers tuned on the paper cases.

    :param gain: 1/s, ee velocity per m of grasp-point error.
    :param max_ee_speed: m/s, the cap on that velocity.
    :param damping: m, the damped least squares' lambda (the non-cooperative capture is near
        full stretch, a singular configuration).
    :param repulsion: m^2 rad^2/s, the potential's gain eta (0: no repulsive term).
    :param influence: m, pairs closer than this repel.
    :param rate_limit: rad/s, every joint's bound (the scenario's ``joint_rate_limit``).
    :param approach: m, the pre-grasp offset: the ee aims at the grasp point moved out along
        the body's outward normal there by ``min(approach, approach_slope * lateral)``, where
        ``lateral`` is the ee's distance from that normal line, so it arrives along the normal
        instead of cutting across the hull (0: aim at the grasp point itself).
    :param approach_slope: how fast that offset shrinks as the ee comes onto the normal line.
    """

    gain: float = 1.5
    max_ee_speed: float = 0.5
    damping: float = 0.05
    repulsion: float = 0.002
    influence: float = 0.05
    rate_limit: float = 0.5
    approach: float = 0.15
    approach_slope: float = 1.5

    def __post_init__(self) -> None:
        for name in ('gain', 'max_ee_speed', 'influence', 'rate_limit'):
            require_positive(name, getattr(self, name))
        for name in ('damping', 'repulsion', 'approach', 'approach_slope'):
            require_non_negative(name, getattr(self, name))


class ResolvedRateGuidance:
    """Joint rates that drive the ee to the moving grasp point, pushed off near obstacles.

    ``u = J^T (J J^T + lambda^2 I)^-1 (v_g + K e) + sum_k eta (1/d_k - 1/d0) / d_k^2 g_k^T``
    over the pairs with ``d_k < d0`` (the gradient of Khatib's potential ``eta/2 (1/d - 1/d0)^2``
    in joint space), then scaled down uniformly to the rate limit. ``e`` is the error to the
    pre-grasp aim point (``ResolvedRateConfig.approach``).
    """

    def __init__(self, scenario: CaptureScenario, config: ResolvedRateConfig | None = None,
                 geometry: CaptureGeometry | None = None) -> None:
        self.config = config or ResolvedRateConfig(rate_limit=scenario.joint_rate_limit)
        self.geometry = geometry or CaptureGeometry(scenario)
        # the body's outward normal at the grasp point, target frame
        body, grasp = scenario.body, scenario.grasp_in_target
        local = grasp - np.asarray(body.center)
        half = np.asarray(body.size) / 2.0
        outward = local - np.clip(local, -half, half)
        self._normal_t = outward / np.linalg.norm(outward)

    def aim(self, nav: NavState, ee: Vector) -> Vector:
        """The point the ee is driven to now (world): the grasp point, or out along the
        normal while the ee is off the normal line."""
        cfg = self.config
        grasp = nav.goal.translation
        normal = nav.goal.rotation @ self._normal_t
        offset = ee - grasp
        lateral = float(np.linalg.norm(offset - (offset @ normal) * normal))
        return grasp + min(cfg.approach, cfg.approach_slope * lateral) * normal

    def __call__(self, nav: NavState) -> Vector:
        cfg = self.config
        state = self.geometry.at(nav)
        error = self.aim(nav, state.ee) - state.ee
        pull = cfg.gain * error
        speed = float(np.linalg.norm(pull))
        if speed > cfg.max_ee_speed:
            pull *= cfg.max_ee_speed / speed
        jacobian = state.ee_jacobian
        ee_velocity = nav.goal_twist[:3] + pull
        rates = jacobian.T @ np.linalg.solve(
            jacobian @ jacobian.T + cfg.damping ** 2 * np.eye(3), ee_velocity)
        distance = state.distances.distance
        near = distance < cfg.influence
        if cfg.repulsion > 0.0 and np.any(near):
            d = np.maximum(distance[near], 1e-3)
            weights = cfg.repulsion * (1.0 / d - 1.0 / cfg.influence) / d ** 2
            rates = rates + weights @ state.gradient[near]
        peak = float(np.abs(rates).max())
        return rates * (cfg.rate_limit / peak) if peak > cfg.rate_limit else rates
