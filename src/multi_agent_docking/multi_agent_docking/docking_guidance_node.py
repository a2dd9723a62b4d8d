"""docking_guidance: one chaser's policy (its own actor file, or the LQR), decentralised.

Chaser ``agent`` observes (:func:`~.core.observation.build_observation`) its own true state
(``docking/chaser_<i>/odom`` at control steps), the target (``docking/target/odom``) and what it
heard of the two others (``docking/chaser_<i>/heard/chaser_<j>``, through its own
:class:`~.core.heard_filter.HeardFilter`), with the episode's eps, and publishes
``docking/chaser_<i>/command`` (force N, torque N m; the actor's under the
:class:`~.core.shield.Shield`) stamped like its inputs; the episode can turn filter and shield
off. The actor is loaded once from ``actor_<agent>.pt`` of the episode's guidance folder. Bad
inputs are rejected and counted; nothing is published for a step until all its inputs are good.
A control step's input is parsed first (NaN/Inf, a quaternion not about z), then its stamp:
older than the next step, or more than ``horizon`` after the newest input taken, is a
``stamp`` rejection (well-formed inputs of a past step completed it again, and its action
moved the heard filter; found by ``tests/fuzz.py``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from nav_msgs.msg import Odometry
from spacegnc_util.ros.conversions import MessageRejected, ns_from_stamp
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.stamp_join import StampJoin
from spacegnc_util.ros.topics import publisher, subscription

from .campaign import shipped_policy
from .core.config import N_AGENTS
from .core.episode import DockingEpisode
from .core.geometry import ports
from .core.heard_filter import HeardFilter
from .core.lqr import LqrController
from .core.observation import build_observation
from .core.policy import act, load_actor
from .core.shield import Shield
from .ros import topics as T
from .ros.messages import command_msg, planar_arrays

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch docking'),
    Param('agent', 0, 'which chaser this node guides (0, 1, 2)', 0, N_AGENTS - 1),
    Param('horizon', 10.0, 'inputs stamped more than this many sim seconds (a control period '
          'at least) after the newest one taken are rejected', 0.0, 1000.0),
)
NS = 1_000_000_000


class DockingGuidanceNode(GraphNode):
    """One chaser's decentralised guidance."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('docking_guidance', **kwargs)
        params = declare(self, PARAMS)
        self._agent = i = params['agent']
        episode = load_section(params['episode_file'], 'docking', DockingEpisode)
        _, self._noise = episode.draws()
        task = episode.task
        if episode.guidance == 'lqr':
            lqr = LqrController(task)
            self._policy = lambda obs: lqr(obs[None, None])[0, 0]
        else:
            folder = shipped_policy() if episode.guidance == 'mappo' else Path(episode.guidance)
            actor = load_actor(folder / f'actor_{i}.pt')
            shield = Shield() if episode.shield else (lambda _obs, action: action)
            self._policy = lambda obs: shield(obs, act(actor, obs).double())
        self._limits = torch.tensor((task.max_force, task.max_force, task.max_torque),
                                    dtype=torch.float64)
        self._period_ns = round(task.period * NS)
        self._horizon_ns = max(round(params['horizon'] * NS), self._period_ns)
        self._next_ns = self._newest_ns = 0
        self._steps = task.steps
        self._listen = HeardFilter(episode.comm, task) if episode.heard_filter else None
        self._rejections = self.rejections
        self._command = publisher(self, T.command(i))
        inputs = {'own': T.chaser_state(i), 'target': T.TARGET}
        inputs.update({f'heard_{j}': T.heard(i, j) for j in range(N_AGENTS) if j != i})
        self._join = StampJoin(inputs)
        for key, topic in inputs.items():
            subscription(self, topic, lambda msg, key=key, topic=topic.name: self._on_input(
                key, topic, msg))

    def _on_input(self, key: str, topic: str, msg: Odometry) -> None:
        ns = ns_from_stamp(msg.header.stamp)
        if ns % self._period_ns:
            return                   # a sub-step state: guidance acts at control steps only
        try:
            values = planar_arrays(msg, topic)
            if ns < self._next_ns or ns > max(self._next_ns, self._newest_ns) + self._horizon_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is before the next '
                                      f'step ({self._next_ns} ns) or past the horizon')
        except MessageRejected as exc:
            self._rejections.reject(topic, exc)
            return
        self._newest_ns = max(self._newest_ns, ns)
        inputs = self._join.add(key, ns, values)
        if inputs is not None:
            self._join.drop_before(ns)
            self._next_ns = ns + self._period_ns
            self._act(ns, dict(zip(self._join.names, inputs, strict=True)))

    def _act(self, ns: int, inputs: dict[str, tuple]) -> None:
        k = ns // self._period_ns
        if k >= self._steps:
            return
        f64, i = torch.float64, self._agent
        position = torch.zeros(1, N_AGENTS, 2, dtype=f64)
        velocity = torch.zeros_like(position)
        theta, rate = torch.zeros(1, N_AGENTS, dtype=f64), torch.zeros(1, N_AGENTS, dtype=f64)
        own_p, own_v, own_theta, own_rate = inputs['own']
        position[0, i], velocity[0, i] = torch.from_numpy(own_p), torch.from_numpy(own_v)
        theta[0, i], rate[0, i] = own_theta, own_rate
        heard_p = position[:, None].repeat(1, N_AGENTS, 1, 1)
        heard_v = velocity[:, None].repeat(1, N_AGENTS, 1, 1)
        for j in range(N_AGENTS):
            if j != i:
                p, v, _, _ = inputs[f'heard_{j}']
                heard_p[0, i, j], heard_v[0, i, j] = torch.from_numpy(p), torch.from_numpy(v)
        if self._listen is not None:
            heard_p, heard_v = self._listen(heard_p, heard_v)
        _, _, theta_t, spin = inputs['target']
        theta_t = torch.tensor([theta_t], dtype=f64)
        port_p, port_v = ports(theta_t, torch.tensor([spin], dtype=f64))
        obs = build_observation(position, velocity, theta, rate, port_p, port_v, theta_t,
                                heard_p, heard_v, self._noise.eps[:, k])[0, i]
        action = self._policy(obs).clamp(-1.0, 1.0)
        self._command.publish(command_msg(ns, (action * self._limits).numpy()))


def main(args=None):
    run(DockingGuidanceNode, 'docking_guidance', args)
