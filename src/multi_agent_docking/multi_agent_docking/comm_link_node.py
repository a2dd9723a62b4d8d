"""comm_link: what each chaser hears of the others, through Table X (:mod:`.core.comm`).

Buffers the chasers' sub-step states (``docking/chaser_<i>/odom``) and, at each control step
``k`` (once all three states stamped ``k`` are in), publishes on
``docking/chaser_<i>/heard/chaser_<j>`` what ``i`` holds of ``j``: delayed, noisy, biased,
quantised, or the last message on a dropout. The noise is the episode's own draw, so the
graph hears exactly what the in-process evaluation does. Bad states are rejected and counted:
NaN/Inf, and stamps off the sub-step grid, not newer than the last sample or more than
``horizon`` after it (a well-formed state of each chaser stamped far ahead made a sample
there, and every real one after it was old; found by ``tests/fuzz.py``).
"""

from __future__ import annotations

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

from .core.comm import LINKS, CommLink
from .core.config import N_AGENTS
from .core.episode import DockingEpisode
from .ros import topics as T
from .ros.messages import planar_arrays, planar_msg

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch docking'),
    Param('horizon', 1.0, 'a state stamped more than this many sim seconds (a control period '
          'at least: the plant sends one period of sub-steps at a time) after the last sample '
          'is rejected', 0.0, 100.0),
)
NS = 1_000_000_000


class CommLinkNode(GraphNode):
    """The six inter-agent links of one episode."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('comm_link', **kwargs)
        params = declare(self, PARAMS)
        episode = load_section(params['episode_file'], 'docking', DockingEpisode)
        _, self._noise = episode.draws()
        task = episode.task
        self._link = CommLink(episode.comm, 1, task.dt)
        self._period_ns = round(task.period * NS)
        self._dt_ns = round(task.dt * NS)
        self._horizon_ns = max(round(params['horizon'] * NS), self._period_ns)
        self._join = StampJoin(range(N_AGENTS))      # chaser -> (position, velocity)
        self._last_ns = -1
        self._rejections = self.rejections
        self._heard = {link: publisher(self, T.heard(*link)) for link in LINKS}
        self._states = [T.chaser_state(i) for i in range(N_AGENTS)]
        for i, topic in enumerate(self._states):
            subscription(self, topic, lambda msg, i=i: self._on_state(i, msg))

    def _on_state(self, i: int, msg: Odometry) -> None:
        topic = self._states[i].name
        try:
            position, velocity, _, _ = planar_arrays(msg, topic)
            ns = ns_from_stamp(msg.header.stamp)
            if ns % self._dt_ns or ns <= self._last_ns \
                    or ns > max(self._last_ns, 0) + self._horizon_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is off the '
                                      f'{self._dt_ns / 1e6:g} ms grid, not newer than '
                                      f'{self._last_ns} ns or past the horizon')
        except MessageRejected as exc:
            self._rejections.reject(topic, exc)
            return
        sample = self._join.add(i, ns, (torch.from_numpy(position), torch.from_numpy(velocity)))
        if sample is not None:
            self._last_ns = ns
            self._link.push(torch.stack([p for p, _ in sample])[None],
                            torch.stack([v for _, v in sample])[None])
            if ns % self._period_ns == 0:
                self._transmit(ns)

    def _transmit(self, ns: int) -> None:
        k = ns // self._period_ns
        if k >= self._noise.normal.shape[1]:
            return
        heard_p, heard_v = self._link.receive(self._noise.normal[:, k], self._noise.uniform[:, k])
        for (i, j), pub in self._heard.items():
            pub.publish(planar_msg(ns, heard_p[0, i, j], heard_v[0, i, j]))


def main(args=None):
    run(CommLinkNode, 'comm_link', args)
