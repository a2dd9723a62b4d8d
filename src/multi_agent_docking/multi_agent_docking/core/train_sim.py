"""The training simulator: ``B`` docking episodes stepped together in torch.

Integration is VMAS's (the paper trained in VMAS): semi-implicit Euler, ``substeps`` per 1 s
control period, zero friction, no gravity: ``v += F/m dt; r += v dt`` (eq. 1) and the same for
``theta`` with ``J = m side^2 / 6`` (eq. 2). Docking (Table I) and the hard collisions are checked
every sub-step, so a chaser cannot fly through its 2 cm docking window between two control
steps. A docked chaser is attached to its port (it rotates with the target) and its actions are
ignored. The episode ends (terminated) when all three have docked, a chaser enters the hard
target radius ``r_h_target`` or, when ``r_h_episode`` > 0, two come closer than it; it is
truncated after ``steps`` control steps. The evaluation simulator (:mod:`.eval_sim`) is separate.

With ``heard_sigma`` > 0 (not in the paper) what each agent hears of the others carries white
Gaussian noise, sigma drawn per episode from U(0, heard_sigma) for positions and a quarter of it
for velocities (Table X's ratio): a policy that has only heard the truth dodges noise-made
phantoms (at 0.2 m evaluation noise, into the target).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from .comm import CommConfig
from .config import N_AGENTS, RewardConfig, TaskConfig
from .geometry import docking_ok, pair_distances, ports, wrap_angle
from .initial import sample_initial
from .observation import STATE_SIZE, broadcast, build_observation, draw_eps
from .reward import reward_terms, total_reward

#: Velocity noise sigma per position noise sigma (Table X: 0.005 m/s per 0.02 m).
VELOCITY_NOISE_RATIO = CommConfig().velocity_sigma / CommConfig().position_sigma


@dataclass
class StepResult:
    """One control step of every environment: rewards ``(B, N)``, flags ``(B,)``."""

    reward: torch.Tensor
    terminated: torch.Tensor
    truncated: torch.Tensor
    docked: torch.Tensor
    collided: torch.Tensor


class TrainingSim:
    """State of ``batch`` environments (float32), reset per environment, stepped together."""

    def __init__(self, batch: int, task: TaskConfig, reward: RewardConfig, seed: int,
                 heard_sigma: float = 0.0) -> None:
        self.batch = batch
        self.heard_sigma = heard_sigma
        self.task = task
        self.reward_cfg = reward
        self._rng = np.random.default_rng(seed)
        self._torch_rng = torch.Generator().manual_seed(seed)
        zeros = torch.zeros(batch, N_AGENTS)
        self.position = torch.zeros(batch, N_AGENTS, 2)
        self.velocity = torch.zeros(batch, N_AGENTS, 2)
        self.theta, self.rate, self.mass = zeros.clone(), zeros.clone(), torch.ones_like(zeros)
        self.spin, self.theta_t = torch.zeros(batch), torch.zeros(batch)
        self.docked = torch.zeros(batch, N_AGENTS, dtype=torch.bool)
        self.step_count = torch.zeros(batch, dtype=torch.long)
        self.sigma = torch.zeros(batch)
        self.reset(torch.ones(batch, dtype=torch.bool))

    def configure(self, task: TaskConfig, reward: RewardConfig) -> None:
        """New curriculum stage: applies to the next resets and steps."""
        self.task, self.reward_cfg = task, reward

    def reset(self, mask: torch.Tensor) -> None:
        """Draw new initial conditions (Table IV) for the environments where ``mask``."""
        n = int(mask.sum())
        if n == 0:
            return
        init = sample_initial(self.task, self._rng, n)
        for name in ('position', 'velocity', 'theta', 'rate', 'mass', 'spin'):
            getattr(self, name)[mask] = torch.as_tensor(getattr(init, name), dtype=torch.float32)
        self.theta_t[mask] = 0.0
        self.docked[mask] = False
        self.step_count[mask] = 0
        if self.heard_sigma > 0:
            self.sigma[mask] = self.heard_sigma * torch.rand(n, generator=self._torch_rng)

    def observation(self) -> torch.Tensor:
        """``(B, N, 10)``: every agent hears the others exactly, or with ``heard_sigma``'s
        noise (and eps)."""
        port_p, port_v = ports(self.theta_t, self.spin)
        eps = draw_eps((self.batch, N_AGENTS), self._torch_rng, torch.float32)
        heard_p, heard_v = broadcast(self.position), broadcast(self.velocity)
        if self.heard_sigma > 0:
            sigma = self.sigma[:, None, None, None]
            heard_p = heard_p + sigma * torch.randn(heard_p.shape, generator=self._torch_rng)
            heard_v = heard_v + VELOCITY_NOISE_RATIO * sigma * torch.randn(
                heard_v.shape, generator=self._torch_rng)
        return build_observation(self.position, self.velocity, self.theta, self.rate, port_p,
                                 port_v, self.theta_t, heard_p, heard_v, eps)

    def state(self) -> torch.Tensor:
        """Critic input ``(B, N, STATE_SIZE)`` (concatenated over agents by the critic)."""
        port_p, _ = ports(self.theta_t, self.spin)
        time_left = 1.0 - self.step_count.float() / self.task.steps
        per_env = torch.stack((100.0 * self.spin, time_left), -1)[:, None].expand(-1, N_AGENTS, 2)
        state = torch.cat((self.position, 10.0 * self.velocity, port_p,
                           wrap_angle(self.theta_t[:, None] - self.theta)[..., None],
                           10.0 * self.rate[..., None], (self.mass - 1.0)[..., None],
                           self.docked.float()[..., None], per_env), -1)
        assert state.shape[-1] == STATE_SIZE
        return state

    def step(self, action: torch.Tensor) -> StepResult:
        """Apply normalised actions ``(B, N, 3)`` in [-1, 1] for one control period."""
        task, cfg = self.task, self.reward_cfg
        limits = torch.tensor((task.max_force, task.max_force, task.max_torque))
        active = ~self.docked
        command = action.clamp(-1.0, 1.0) * limits * active[..., None]
        inertia = self.mass * task.side ** 2 / 6.0
        dt = task.dt
        just_docked = torch.zeros_like(self.docked)
        hit_target = torch.zeros(self.batch, dtype=torch.bool)
        hit_agent = torch.zeros(self.batch, dtype=torch.bool)
        for _ in range(task.substeps):
            self.velocity = self.velocity + command[..., :2] / self.mass[..., None] * dt
            self.position = self.position + self.velocity * dt
            self.rate = self.rate + command[..., 2] / inertia * dt
            self.theta = self.theta + self.rate * dt
            self.theta_t = self.theta_t + self.spin * dt
            port_p, port_v = ports(self.theta_t, self.spin)
            docking = ~self.docked & docking_ok(self.position, self.velocity, self.theta, port_p,
                                                port_v, self.theta_t, task)
            just_docked |= docking
            self.docked |= docking
            self._attach(port_p, port_v)
            centre = torch.linalg.vector_norm(self.position, dim=-1)
            hit_target |= (~self.docked & (centre < cfg.r_h_target)).any(-1)
            if cfg.r_h_episode > 0:
                hit_agent |= (pair_distances(self.position) < cfg.r_h_episode).flatten(1).any(-1)
        self.step_count += 1
        port_p, port_v = ports(self.theta_t, self.spin)
        terms = reward_terms(port_p - self.position, port_v - self.velocity,
                             wrap_angle(self.theta_t[:, None] - self.theta), command,
                             torch.linalg.vector_norm(self.position, dim=-1),
                             pair_distances(self.position), just_docked, cfg, task.period)
        reward = total_reward(terms, active)
        collided = hit_target | hit_agent
        terminated = collided | self.docked.all(-1)
        truncated = ~terminated & (self.step_count >= task.steps)
        return StepResult(reward, terminated, truncated, self.docked.clone(), collided)

    def _attach(self, port_p: torch.Tensor, port_v: torch.Tensor) -> None:
        """Docked chasers sit on their ports, aligned with and spinning like the target."""
        d = self.docked
        self.position = torch.where(d[..., None], port_p, self.position)
        self.velocity = torch.where(d[..., None], port_v, self.velocity)
        self.theta = torch.where(d, self.theta_t[:, None].expand_as(self.theta), self.theta)
        self.rate = torch.where(d, self.spin[:, None].expand_as(self.rate), self.rate)
