"""The evaluation simulator: a plain double integrator, separate from the training one.

As the paper evaluated its exported policy in "a separate double-integrator dynamics simulator",
this one shares only the task definition, the observation and the docking criteria with
:mod:`.train_sim`: it integrates eq. (1)-(2) exactly over each sub-step (zero-order hold:
``r += v dt + a dt^2 / 2``, ``v += a dt``) in float64, and the agents hear each other through
the communication link of Table X (:mod:`.comm`).

Verdict per episode (the first event decides): success when all three have docked (Table I,
checked every sub-step); ``inter_agent_collision`` when two centres come closer than
``inter_collision``; ``target_collision`` when an undocked centre comes closer to the target
centre than ``target_collision``; ``timeout`` after 120 s. With ``stop_on_collision=False``
collisions are only recorded (the paper's collision-agnostic LQR fuel reference) and the
verdict is success or timeout on docking alone.

Fuel per agent: ``sum_k (|f_x| + |f_y|) period`` of the commanded force until it docks or the
episode ends (Table XII).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import torch

from .comm import CommConfig, CommLink, EpisodeNoise
from .config import TaskConfig
from .geometry import docking_ok, min_pair_distance, ports
from .initial import InitialState
from .observation import build_observation

#: A controller maps observations ``(E, N, 10)`` to normalised actions ``(E, N, 3)``.
Controller = Callable[[torch.Tensor], torch.Tensor]

CAUSES = ('', 'inter_agent_collision', 'target_collision', 'timeout')


@dataclass
class Outcome:
    """Per episode ``(E,)`` unless noted; ``cause`` indexes :data:`CAUSES`.

    ``dock_time``: when the last agent docked, s (nan if not all did); ``fuel (E, N)``, N s;
    ``inter_collision``: two agents came closer than ``inter_collision`` at some time;
    ``trajectory (E, steps + 1, N, 2)`` positions per control step when recorded.
    """

    success: torch.Tensor
    cause: torch.Tensor
    min_distance: torch.Tensor
    fuel: torch.Tensor
    dock_time: torch.Tensor
    inter_collision: torch.Tensor
    docked: torch.Tensor
    trajectory: torch.Tensor | None = None


def simulate(controller: Controller, init: InitialState, noise: EpisodeNoise, task: TaskConfig,
             comm: CommConfig, stop_on_collision: bool = True, record: bool = False) -> Outcome:
    """Run ``len(init)`` episodes to their verdicts."""
    f64 = torch.float64
    position = torch.from_numpy(init.position).to(f64)
    velocity = torch.from_numpy(init.velocity).to(f64)
    theta, rate = torch.from_numpy(init.theta).to(f64), torch.from_numpy(init.rate).to(f64)
    mass, spin = torch.from_numpy(init.mass).to(f64), torch.from_numpy(init.spin).to(f64)
    inertia = mass * task.side ** 2 / 6.0
    e = len(init)
    theta_t = torch.zeros(e, dtype=f64)
    docked = torch.zeros_like(theta, dtype=torch.bool)
    done = torch.zeros(e, dtype=torch.bool)
    cause = torch.zeros(e, dtype=torch.long)
    fuel = torch.zeros_like(theta)
    dock_time = torch.full((e,), math.nan, dtype=f64)
    min_distance = min_pair_distance(position)
    inter_collision = min_distance < task.inter_collision
    limits = torch.tensor((task.max_force, task.max_force, task.max_torque), dtype=f64)
    link = CommLink(comm, e)
    buffer: deque[torch.Tensor] = deque([torch.cat((position, velocity), -1)],
                                        maxlen=comm.delay_substeps(task.dt) + 1)
    dt = task.dt
    path = [position.clone()] if record else []
    for k in range(task.steps):
        port_p, port_v = ports(theta_t, spin)
        heard_p, heard_v = link.transmit(buffer[0], noise.normal[:, k], noise.uniform[:, k])
        obs = build_observation(position, velocity, theta, rate, port_p, port_v, theta_t,
                                heard_p, heard_v, noise.eps[:, k])
        with torch.no_grad():
            action = controller(obs).to(f64).clamp(-1.0, 1.0)
        live = ~docked & ~done[:, None]
        command = action * limits * live[..., None]
        fuel += command[..., :2].abs().sum(-1) * task.period
        accel = command[..., :2] / mass[..., None]
        alpha = command[..., 2] / inertia
        for s in range(task.substeps):
            position = position + velocity * dt + 0.5 * accel * dt * dt
            velocity = velocity + accel * dt
            theta = theta + rate * dt + 0.5 * alpha * dt * dt
            rate = rate + alpha * dt
            theta_t = theta_t + spin * dt
            port_p, port_v = ports(theta_t, spin)
            newly = ~docked & ~done[:, None] & docking_ok(position, velocity, theta, port_p,
                                                          port_v, theta_t, task)
            docked |= newly
            d = docked
            position = torch.where(d[..., None], port_p, position)
            velocity = torch.where(d[..., None], port_v, velocity)
            theta = torch.where(d, theta_t[:, None].expand_as(theta), theta)
            rate = torch.where(d, spin[:, None].expand_as(rate), rate)
            accel = accel * ~d[..., None]
            alpha = alpha * ~d
            buffer.append(torch.cat((position, velocity), -1))
            t = k * task.period + (s + 1) * dt
            distance = min_pair_distance(position)
            min_distance = torch.where(done, min_distance, torch.minimum(min_distance, distance))
            close = ~done & (distance < task.inter_collision)
            inter_collision |= close
            centre = torch.linalg.vector_norm(position, dim=-1)
            hit_target = ~done & (~docked & (centre < task.target_collision)).any(-1)
            all_docked = ~done & docked.all(-1)
            if stop_on_collision:
                for flag, code in ((close, 1), (hit_target, 2)):
                    cause = torch.where(flag & (cause == 0), code, cause)
                    done |= flag
            dock_time = torch.where(all_docked, t, dock_time)
            done |= all_docked
        if record:
            path.append(position.clone())
    cause = torch.where(~done, 3, cause)
    success = done & (cause == 0)
    return Outcome(success, cause, min_distance, fuel, dock_time, inter_collision, docked,
                   torch.stack(path, 1) if record else None)
