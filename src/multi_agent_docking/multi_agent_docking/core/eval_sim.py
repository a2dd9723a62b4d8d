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

:class:`EvalPlant` is the plant alone, one control step at a time (the docking plant node runs
it for one episode); :func:`simulate` closes the loop with the links and a controller.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import torch

from .comm import CommConfig, CommLink, EpisodeNoise
from .config import TaskConfig
from .geometry import docking_ok, min_pair_distance, ports
from .heard_filter import HeardFilter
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
    ``trajectory (E, steps + 1, N, 2)`` positions per control step when recorded (held from the
    step an episode ends).
    """

    success: torch.Tensor
    cause: torch.Tensor
    min_distance: torch.Tensor
    fuel: torch.Tensor
    dock_time: torch.Tensor
    inter_collision: torch.Tensor
    docked: torch.Tensor
    trajectory: torch.Tensor | None = None


class EvalPlant:
    """``E`` episodes' chasers and target, stepped one control period at a time (float64).

    :param on_substep: called with (position, velocity) ``(E, N, 2)`` after every sub-step
        (the communication link's delay buffer listens here).
    """

    def __init__(self, init: InitialState, task: TaskConfig, stop_on_collision: bool = True,
                 on_substep: Callable[[torch.Tensor, torch.Tensor], None] | None = None
                 ) -> None:
        f64 = torch.float64
        self.task, self.stop_on_collision = task, stop_on_collision
        self._on_substep = on_substep
        self.position = torch.from_numpy(init.position).to(f64)
        self.velocity = torch.from_numpy(init.velocity).to(f64)
        self.theta = torch.from_numpy(init.theta).to(f64)
        self.rate = torch.from_numpy(init.rate).to(f64)
        self.mass = torch.from_numpy(init.mass).to(f64)
        self.spin = torch.from_numpy(init.spin).to(f64)
        e = len(init)
        self.k = 0
        self.theta_t = torch.zeros(e, dtype=f64)
        self.docked = torch.zeros_like(self.theta, dtype=torch.bool)
        self.done = torch.zeros(e, dtype=torch.bool)
        self.cause = torch.zeros(e, dtype=torch.long)
        self.fuel = torch.zeros_like(self.theta)
        self.dock_time = torch.full((e,), math.nan, dtype=f64)
        self.min_distance = min_pair_distance(self.position)
        self.inter_collision = self.min_distance < task.inter_collision
        self._limits = torch.tensor((task.max_force, task.max_force, task.max_torque),
                                    dtype=f64)

    @property
    def finished(self) -> bool:
        return self.k >= self.task.steps or bool(self.done.all())

    def ports(self) -> tuple[torch.Tensor, torch.Tensor]:
        return ports(self.theta_t, self.spin)

    def step(self, action: torch.Tensor) -> None:
        """Hold the normalised actions ``(E, N, 3)`` (clipped to [-1, 1]) for one period."""
        task, dt = self.task, self.task.dt
        live = ~self.docked & ~self.done[:, None]
        command = action.to(torch.float64).clamp(-1.0, 1.0) * self._limits * live[..., None]
        self.fuel += command[..., :2].abs().sum(-1) * task.period
        accel = command[..., :2] / self.mass[..., None]
        alpha = command[..., 2] / (self.mass * task.side ** 2 / 6.0)
        for s in range(task.substeps):
            self.position = self.position + self.velocity * dt + 0.5 * accel * dt * dt
            self.velocity = self.velocity + accel * dt
            self.theta = self.theta + self.rate * dt + 0.5 * alpha * dt * dt
            self.rate = self.rate + alpha * dt
            self.theta_t = self.theta_t + self.spin * dt
            self._dock()
            accel = accel * ~self.docked[..., None]
            alpha = alpha * ~self.docked
            self._judge(self.k * task.period + (s + 1) * dt)
            if self._on_substep is not None:
                self._on_substep(self.position, self.velocity)
        self.k += 1

    def _dock(self) -> None:
        """Table I for the undocked; the docked sit on their ports, turning with the target."""
        port_p, port_v = self.ports()
        self.docked |= ~self.done[:, None] & docking_ok(
            self.position, self.velocity, self.theta, port_p, port_v, self.theta_t, self.task)
        d = self.docked
        self.position = torch.where(d[..., None], port_p, self.position)
        self.velocity = torch.where(d[..., None], port_v, self.velocity)
        self.theta = torch.where(d, self.theta_t[:, None].expand_as(self.theta), self.theta)
        self.rate = torch.where(d, self.spin[:, None].expand_as(self.rate), self.rate)

    def _judge(self, t: float) -> None:
        """Collisions, docking and the minimum distance after a sub-step ending at ``t``."""
        done = self.done
        distance = min_pair_distance(self.position)
        self.min_distance = torch.where(done, self.min_distance,
                                        torch.minimum(self.min_distance, distance))
        close = ~done & (distance < self.task.inter_collision)
        self.inter_collision |= close
        centre = torch.linalg.vector_norm(self.position, dim=-1)
        hit_target = ~done & (~self.docked & (centre < self.task.target_collision)).any(-1)
        all_docked = ~done & self.docked.all(-1)
        if self.stop_on_collision:
            for flag, code in ((close, 1), (hit_target, 2)):
                self.cause = torch.where(flag & (self.cause == 0), code, self.cause)
                self.done |= flag
        self.dock_time = torch.where(all_docked, t, self.dock_time)
        self.done |= all_docked

    def outcome(self, trajectory: torch.Tensor | None = None) -> Outcome:
        cause = torch.where(~self.done, 3, self.cause)
        return Outcome(self.done & (cause == 0), cause, self.min_distance, self.fuel,
                       self.dock_time, self.inter_collision, self.docked, trajectory)


def simulate(controller: Controller, init: InitialState, noise: EpisodeNoise, task: TaskConfig,
             comm: CommConfig, stop_on_collision: bool = True, record: bool = False,
             heard_filter: bool = True) -> Outcome:
    """Run ``len(init)`` episodes to their verdicts.

    :param heard_filter: the agents filter what they hear (:mod:`.heard_filter`); False: they
        observe it as received, as in the paper.
    """
    link = CommLink(comm, len(init), task.dt)
    listen = HeardFilter(comm, task) if heard_filter else None
    plant = EvalPlant(init, task, stop_on_collision, on_substep=link.push)
    link.push(plant.position, plant.velocity)
    path = [plant.position.clone()] if record else []
    while not plant.finished:
        k = plant.k
        heard_p, heard_v = link.receive(noise.normal[:, k], noise.uniform[:, k])
        if listen is not None:
            heard_p, heard_v = listen(heard_p, heard_v)
        port_p, port_v = plant.ports()
        obs = build_observation(plant.position, plant.velocity, plant.theta, plant.rate,
                                port_p, port_v, plant.theta_t, heard_p, heard_v,
                                noise.eps[:, k])
        was_done = plant.done.clone()
        with torch.no_grad():
            plant.step(controller(obs))
        if record:     # an episode that has ended keeps its last position
            path.append(torch.where(was_done[:, None, None], path[-1], plant.position))
    if record:
        path += [path[-1]] * (task.steps + 1 - len(path))
    return plant.outcome(torch.stack(path, 1) if record else None)
