"""Target, ports and docking criteria (Tables I-II), batched in torch over ``(..., agent)``.

Shapes: ``B`` environments (any leading batch shape), ``N`` agents; positions ``(B, N, 2)``,
angles ``(B, N)``, target angle and spin ``(B,)``. The target spins about the inertial origin at
``omega`` rad/s with angle ``theta_t`` (0 at t = 0); port ``i`` is ``R(theta_t) PORTS_0[i]``.
"""

from __future__ import annotations

import math

import torch

from .config import PORTS_0, TaskConfig


def ports(theta_t: torch.Tensor, omega: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Port positions and velocities ``(B, N, 2)`` of a target at angle/spin ``(B,)``.

    ``v = omega x p`` (planar: ``omega (-p_y, p_x)``).
    """
    p0 = torch.tensor(PORTS_0, dtype=theta_t.dtype, device=theta_t.device)
    c, s = torch.cos(theta_t)[..., None], torch.sin(theta_t)[..., None]
    x = c * p0[:, 0] - s * p0[:, 1]
    y = s * p0[:, 0] + c * p0[:, 1]
    position = torch.stack((x, y), dim=-1)
    velocity = omega[..., None, None] * torch.stack((-y, x), dim=-1)
    return position, velocity


def wrap_angle(angle: torch.Tensor) -> torch.Tensor:
    """Into [-pi, pi)."""
    return torch.remainder(angle + math.pi, 2 * math.pi) - math.pi


def docking_ok(position: torch.Tensor, velocity: torch.Tensor, theta: torch.Tensor,
               port_position: torch.Tensor, port_velocity: torch.Tensor,
               theta_t: torch.Tensor, task: TaskConfig) -> torch.Tensor:
    """Table I, per agent ``(B, N)`` bool.

    Relative to the port: ``|r_rel| <= dock_position``; closing speed along the port's inward
    normal ``<= dock_approach`` (moving away is not approaching); ``|lateral speed| <=
    dock_lateral``; ``|theta_t - theta| <= dock_angle``.
    """
    offset = position - port_position
    rel_velocity = velocity - port_velocity
    normal = port_position / torch.linalg.vector_norm(port_position, dim=-1, keepdim=True)
    closing = -(rel_velocity * normal).sum(-1)
    lateral = rel_velocity[..., 0] * -normal[..., 1] + rel_velocity[..., 1] * normal[..., 0]
    angle = wrap_angle(theta_t[..., None] - theta)
    return ((torch.linalg.vector_norm(offset, dim=-1) <= task.dock_position)
            & (closing <= task.dock_approach) & (lateral.abs() <= task.dock_lateral)
            & (angle.abs() <= task.dock_angle))


def pair_distances(position: torch.Tensor) -> torch.Tensor:
    """Centre distances ``(B, N, N)``, ``inf`` on the diagonal."""
    distance = torch.linalg.vector_norm(position[..., :, None, :] - position[..., None, :, :],
                                        dim=-1)
    n = position.shape[-2]
    eye = torch.eye(n, dtype=torch.bool, device=position.device)
    return distance.masked_fill(eye, math.inf)


def min_pair_distance(position: torch.Tensor) -> torch.Tensor:
    """Smallest inter-agent distance of each environment ``(B,)``."""
    return pair_distances(position).flatten(-2).amin(-1)
