"""What an agent observes (paper 004, section VI) and what the centralised critic sees.

One ``build_observation`` serves training, the evaluation simulator and the guidance node.
Agent ``i`` observes, in the inertial frame, with fixed scales so every entry is of order one
(the scales are part of the policy, saved with it):

====  ==================================================  ========
index  quantity                                           scale
====  ==================================================  ========
0-1    r_port,i - r_i (m)                                 1
2-3    v_port,i - v_i (m/s)                               10
4      theta_t - theta_i, wrapped (rad)                   1
5      own rate theta_dot_i (rad/s)                       10
6-7    (r_nearest - r_i) * eps (m), as heard              1
8-9    (v_nearest - v_i) * eps (m/s), as heard            10
====  ==================================================  ========

``eps ~ U(0.95, 1.05)`` per component, drawn anew every step. The nearest agent is the one whose
*heard* position is closest; in training what is heard is the truth, in evaluation it has passed
through the communication link (:mod:`.comm`).
"""

from __future__ import annotations

import torch

from .geometry import wrap_angle

OBS_SIZE = 10
#: Per-entry scale of the observation (see the module table).
OBS_SCALE = (1.0, 1.0, 10.0, 10.0, 1.0, 10.0, 1.0, 1.0, 10.0, 10.0)
#: Critic input per agent: position, velocity, port position, theta_rel, rate, mass - 1,
#: docked flag, spin rate (rad/s, x100), time left (fraction).
STATE_SIZE = 12


def nearest_heard(position: torch.Tensor, heard_position: torch.Tensor,
                  heard_velocity: torch.Tensor, velocity: torch.Tensor
                  ) -> tuple[torch.Tensor, torch.Tensor]:
    """Relative position and velocity ``(B, N, 2)`` of each agent's nearest heard neighbour.

    :param heard_position: ``(B, N, N, 2)``: ``[b, i, j]`` is what ``i`` holds of ``j``
        (the diagonal is ignored).
    """
    rel_position = heard_position - position[..., :, None, :]
    rel_velocity = heard_velocity - velocity[..., :, None, :]
    distance = torch.linalg.vector_norm(rel_position, dim=-1)
    n = position.shape[-2]
    distance = distance.masked_fill(torch.eye(n, dtype=torch.bool, device=position.device),
                                    float('inf'))
    index = distance.argmin(-1)[..., None, None].expand(*distance.shape[:-1], 1, 2)
    return (rel_position.gather(-2, index).squeeze(-2),
            rel_velocity.gather(-2, index).squeeze(-2))


def build_observation(position: torch.Tensor, velocity: torch.Tensor, theta: torch.Tensor,
                      rate: torch.Tensor, port_position: torch.Tensor,
                      port_velocity: torch.Tensor, theta_t: torch.Tensor,
                      heard_position: torch.Tensor, heard_velocity: torch.Tensor,
                      eps: torch.Tensor) -> torch.Tensor:
    """Scaled observations ``(B, N, 10)`` (module table).

    :param position, velocity: own true states ``(B, N, 2)``; :param theta, rate: ``(B, N)``.
    :param port_position, port_velocity: ``(B, N, 2)``; :param theta_t: target angle ``(B,)``.
    :param heard_position, heard_velocity: ``(B, N, N, 2)`` (see :func:`nearest_heard`).
    :param eps: multiplicative noise ``(B, N, 4)``.
    """
    near_position, near_velocity = nearest_heard(position, heard_position, heard_velocity,
                                                 velocity)
    obs = torch.cat((port_position - position, port_velocity - velocity,
                     wrap_angle(theta_t[..., None] - theta)[..., None], rate[..., None],
                     torch.cat((near_position, near_velocity), -1) * eps), dim=-1)
    return obs * torch.tensor(OBS_SCALE, dtype=obs.dtype, device=obs.device)


def broadcast(x: torch.Tensor) -> torch.Tensor:
    """``(B, N, 2)`` -> ``(B, N, N, 2)``: every agent hears every other exactly."""
    n = x.shape[-2]
    return x[..., None, :, :].expand(*x.shape[:-2], n, n, x.shape[-1])


def draw_eps(shape: tuple[int, ...], generator: torch.Generator, dtype: torch.dtype
             ) -> torch.Tensor:
    """``eps ~ U(0.95, 1.05)`` of shape ``(*shape, 4)``."""
    return 0.95 + 0.1 * torch.rand(*shape, 4, generator=generator, dtype=dtype)
