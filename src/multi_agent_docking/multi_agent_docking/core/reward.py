"""Reward of eq. (3)-(4) of paper 004, per agent, with the smooth collision penalties.

``r_i = -r_rel^T K r_rel - k theta_rel^2 - v_rel^T Q v_rel - a^T P a + incentives (4)
+ docking bonus + Gamma_target + Gamma_inter``, on the state at the end of a control step, with
``a`` the commanded force/torque in N and N m; plus, ours, ``-fuel_l1 (|f_x| + |f_y|) period``,
Table XII's fuel of the step (0 by default, as in the paper). An agent that docked in an earlier
step is attached to its port and gets 0; the step it docks in, it gets its terms and the bonus.
"""

from __future__ import annotations

import math

import torch

from .config import RewardConfig


def penalty_shape(distance: torch.Tensor, hard: float, soft: float) -> torch.Tensor:
    """``sin(pi/2 clip((soft - d) / (soft - hard), 0, 1))``: 0 beyond soft, 1 inside hard."""
    return torch.sin(0.5 * math.pi * ((soft - distance) / (soft - hard)).clamp(0.0, 1.0))


def reward_terms(rel_position: torch.Tensor, rel_velocity: torch.Tensor,
                 theta_rel: torch.Tensor, action: torch.Tensor, centre_distance: torch.Tensor,
                 pair_distance: torch.Tensor, just_docked: torch.Tensor,
                 cfg: RewardConfig, period: float = 1.0) -> dict[str, torch.Tensor]:
    """Each term of eq. (3) per agent ``(B, N)``.

    :param rel_position, rel_velocity: agent relative to its port ``(B, N, 2)``.
    :param theta_rel: ``(B, N)`` rad. :param action: force/torque ``(B, N, 3)``, N and N m.
    :param centre_distance: agent to target centre ``(B, N)``, m.
    :param pair_distance: ``(B, N, N)`` with ``inf`` on the diagonal.
    :param just_docked: ``(B, N)`` bool, docked during this step.
    :param period: the control period the command is held for, s (Table III's 1 s).
    """
    distance = torch.linalg.vector_norm(rel_position, dim=-1)
    incentive = torch.where(distance <= 1.0, cfg.incentive_1, 0.0) + torch.where(
        distance < 0.2, cfg.incentive_2, 0.0)
    return {
        'position': -cfg.k_position * (rel_position ** 2).sum(-1),
        'angle': -cfg.k_angle * theta_rel ** 2,
        'velocity': -cfg.q_velocity * (rel_velocity ** 2).sum(-1),
        'fuel': -cfg.p_action * (action ** 2).sum(-1),
        'fuel_l1': -cfg.fuel_l1 * action[..., :2].abs().sum(-1) * period,
        'incentive': incentive.to(distance.dtype),
        'dock_bonus': cfg.dock_bonus * just_docked.to(distance.dtype),
        'target_collision': -cfg.c_target * penalty_shape(centre_distance, cfg.r_h_target,
                                                          cfg.r_s_target),
        'inter_collision': -cfg.c_inter * penalty_shape(pair_distance, cfg.r_h_inter,
                                                        cfg.r_s_inter).sum(-1),
    }


def total_reward(terms: dict[str, torch.Tensor], active: torch.Tensor) -> torch.Tensor:
    """Sum of the terms for agents ``active`` (not docked before this step), else 0."""
    return torch.stack(tuple(terms.values())).sum(0) * active.to(terms['position'].dtype)
