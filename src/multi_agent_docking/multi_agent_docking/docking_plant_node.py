"""docking_plant: the evaluation plant of one episode (:class:`~.core.eval_sim.EvalPlant`).

Lockstep: publishes every chaser's state at each 0.1 s sub-step on ``docking/chaser_<i>/odom``,
the target on ``docking/target/odom`` and ``/clock`` at each 1 s control step ``k``, then waits
until the commands stamped ``k`` of all three chasers (``docking/chaser_<i>/command``) have
arrived and integrates the period. NaN/Inf commands and stamps other than ``k`` are rejected,
counted on ``episode/status`` and logged once per kind: the plant never integrates them. At the
verdict it writes ``result_file`` (the in-process evaluation's row, as JSON) and publishes it.

Hostile input (``RELIABILITY.md``): chaser ``i``'s command is taken from
``docking_guidance_<i>`` only (:mod:`spacegnc_util.ros.trusted`; the rest is counted as
``rejected.untrusted``). Before, a command from anyone stamped with the current step was
integrated (clipped to the thrusters' limits), in place of the chaser's own or before it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import torch
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock
from spacegnc_util.ros.conversions import (
    MessageRejected,
    ns_from_stamp,
    stamp_from_ns,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.recorder_gate import recorder_listens
from spacegnc_util.ros.topics import publisher
from spacegnc_util.ros.trusted import TrustedInputs

from .core.config import N_AGENTS
from .core.episode import DockingEpisode
from .core.eval_sim import EvalPlant
from .core.evaluation import outcome_rows
from .ros import topics as T
from .ros.messages import command_array, planar_msg

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch docking'),
    Param('result_file', '', 'where to write the verdict row (JSON); empty: none'),
    Param('recorder', '', 'step 0 waits until the node of this name subscribes to every topic '
          'that has a publisher (the launcher names its recorder; "" = none)'),
    Param('min_publishers', 3, 'step 0 waits until the three command topics have this many '
          'publishers in all (3: the guidance nodes)', 0, 100),
)
NS = 1_000_000_000


class DockingPlantNode(GraphNode):
    """The chasers and the target of one episode, stepped when the three commands arrive."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('docking_plant', **kwargs)
        params = declare(self, PARAMS)
        self._episode = load_section(params['episode_file'], 'docking', DockingEpisode)
        self._result_file = params['result_file']
        self._min_publishers = params['min_publishers']
        self._recorder = params['recorder']
        init, _ = self._episode.draws()
        task = self._episode.task
        self._dt_ns = round(task.dt * NS)
        self._substep = 0
        self._plant = EvalPlant(init, task, self._episode.stop_on_collision,
                                on_substep=self._on_substep)
        self._limits = torch.tensor((task.max_force, task.max_force, task.max_torque),
                                    dtype=torch.float64)
        self._states = [publisher(self, T.chaser_state(i)) for i in range(N_AGENTS)]
        self._target = publisher(self, T.TARGET)
        self._clock_pub = publisher(self, T.CLOCK)
        self._rejections = self.rejections
        self._commands: dict[int, torch.Tensor] = {}
        self._command_topics = [T.command(i) for i in range(N_AGENTS)]
        trusted = TrustedInputs(self, self._rejections)
        for i, topic in enumerate(self._command_topics):
            trusted.subscription(topic, lambda msg, i=i: self._on_command(i, msg))
        self._start_timer = self.create_timer(0.2, self._on_start)

    def _on_start(self) -> None:
        publishers = sum(self.count_publishers(topic.name) for topic in self._command_topics)
        if publishers < self._min_publishers or not recorder_listens(self, self._recorder):
            return
        self._start_timer.cancel()
        self._publish_states()
        self._publish_control()

    def _on_substep(self, position: torch.Tensor, velocity: torch.Tensor) -> None:
        self._substep += 1
        self._publish_states()

    def _publish_states(self) -> None:
        ns = self._substep * self._dt_ns
        p = self._plant
        for i, pub in enumerate(self._states):
            pub.publish(planar_msg(ns, p.position[0, i], p.velocity[0, i],
                                   float(p.theta[0, i]), float(p.rate[0, i])))
        self._clock_pub.publish(Clock(clock=stamp_from_ns(ns)))

    def _publish_control(self) -> None:
        p = self._plant
        self._target.publish(planar_msg(self._substep * self._dt_ns, (0.0, 0.0), (0.0, 0.0),
                                        float(p.theta_t[0]), float(p.spin[0])))

    def _on_command(self, i: int, msg: WrenchStamped) -> None:
        if self._plant.finished:
            return
        topic = self._command_topics[i].name
        try:
            force = torch.from_numpy(command_array(msg, topic))
            expected = self._plant.k * self._plant.task.substeps * self._dt_ns
            if ns_from_stamp(msg.header.stamp) != expected:
                raise MessageRejected('stamp', f'{topic}: stamp {ns_from_stamp(msg.header.stamp)}'
                                      f' ns is not the current step ({expected} ns)')
        except MessageRejected as exc:
            self._rejections.reject(topic, exc)
            return
        self._commands[i] = force / self._limits
        if len(self._commands) == N_AGENTS:
            action = torch.stack([self._commands[j] for j in range(N_AGENTS)])[None]
            self._commands.clear()
            self._plant.step(action)
            self._publish_control()
            if self._plant.finished:
                self._finish()

    def _finish(self) -> None:
        row = {'seed': self._episode.seed, **outcome_rows(self._plant.outcome())[0],
               'rejected': dict(self._rejections.counts)}
        verdict = 'SUCCESS' if row['success'] else f'FAILURE ({row["cause"]})'
        self.get_logger().info(f'verdict: {verdict} at step {self._plant.k}')
        self._rejections.publish(message=f'verdict: {verdict}')
        if self._result_file:
            path = Path(self._result_file)
            tmp = path.with_suffix('.tmp')
            tmp.write_text(json.dumps(row))
            tmp.replace(path)


def main(args=None):
    run(DockingPlantNode, 'docking_plant', args)
