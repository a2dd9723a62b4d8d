"""episode_monitor: the papers' errors and verdict, judged from the true states.

At every sample tick it computes e_pax, e_ptx, e_alpha from the true ee pose, base attitude and
goal (the errors of the task its section names, as the in-process loop judges them); at every
check tick the smallest singular value of the GJM and, where its section asks, the arm's
clearance to the target and its base (``min_clearance``, ``closest_pair``; from the true joints
and goal: :mod:`episode_loop.core.clearance`). It publishes them on ``episode/status``,
and when the episode ends (time limit or singular configuration) the verdict, which it also
writes to ``result_file``. It also listens to ``servicer/joint_health`` at its sample ticks
(paper 002): the status and the result name each failed joint with the first sample it was
reported locked (``failures``: ``5@120.00``), as a telemetry ground station would.

A watched node that dies ends the episode, ``lost_node:<name>``: every node writes
``episode/alive/<name>`` each second (``node_main.announce_alive``), and a node whose messages
stop for ``alive_timeout`` wall seconds is lost (only the node's own count: another publisher
on its topic is refused, ``untrusted``). DDS's own liveliness (a lease, its lapse an event)
did this first; in 5 of 160 lockstep kills of the fault matrix no lapse came. The time runs
from the episode's first input at the earliest: in one realtime fault trial the recorder's
messages stopped for over 5 s while eight SCHED_FIFO nodes started up on two cores, before
tick 0, and a live recorder was named lost. The watch timer judges only when it fires on time:
after the monitor itself was starved, the messages queued behind it are read first.

A node killed before its first message reached the monitor (under load: ``plant_sim`` killed at
0.7 s, ``ctc_controller`` at 0.9 s) has none to stop; silence stands in, as a lockstep graph
stops when any of its nodes does. No input for ``silence_timeout`` wall seconds after the first,
the plant never heard from, is a lost plant (the source of every state judged here); no input
for :data:`UNHEARD_SILENCE` times that (7.5 s), a node on the graph through that whole silence
(its publisher there: it outlives a killed node by the participant lease, 20 s) never heard from
is lost. Longer than a heard node's ``alive_timeout`` (its last message came at most a second
before it died), so that one is named first; shorter than the plant's ``effort_timeout``
(10 s), whose safe hold ends the silence (the plant steps on): at twice ``silence_timeout`` the
fault matrix had ``nav_noise`` killed at 0.58 s, never heard from, and no verdict. A healthy
graph is never silent, so neither rule can end one; a realtime plant goes on publishing in its
safe hold, so there only the launcher names a node killed that early. (Judging a publisher on
the graph for 8 s whose DDS liveliness was never asserted was tried: in 3 of 56 fault trials the
monitor had not yet seen a live node alive 8 s after its publisher came, and named it instead of
the node killed.)
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np
import pinocchio as pin
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from space_manipulator_dynamics.core.model import ServicerModel
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    MessageRejected,
    joint_state_arrays,
    odometry_arrays,
    se3_from_pose,
    seconds_from_ns,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.joint_health import failed_joints
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.stamp_filter import subscribe_by_stamp
from spacegnc_util.ros.stamp_join import StampJoin
from spacegnc_util.ros.trusted import TrustedInputs

from .core.clearance import ClearanceMonitor
from .core.episode_setup import MonitorSetup
from .core.verdict import Verdict, evaluate
from .tasks import get_task

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (monitor section)'),
    Param('result_file', '', 'JSON file for the error series and verdict ("" = none)'),
    Param('watch_nodes', ['plant_sim', 'target_sim', 'nav_noise', 'guidance', 'ctc_controller',
                          'state_publisher', 'recorder'],
          'nodes whose disappearance from the graph ends the episode as a failure (one that '
          'never came, the recorder of a run that records nothing, is never lost)'),
    Param('alive_timeout', 5.0, "wall seconds without a message on a watched node's "
          'episode/alive topic, once one came, that end the episode as lost_node:<name> (each '
          'node writes one a second)', 0.1, 3600.0),
    Param('silence_timeout', 5.0, 'wall seconds without any input, after the first, that '
          'stand for a lost plant_sim never heard from on its alive topic (1.5 times that: '
          "for any watched node on the graph never heard from; keep it under the plant's "
          'effort_timeout / 1.5)', 0.1, 3600.0),
)

#: The node whose silence the monitor judges: it publishes every true state.
PLANT = 'plant_sim'
#: ``silence_timeout`` times this: the silence that names a node on the graph never heard from.
UNHEARD_SILENCE = 1.5


class EpisodeMonitorNode(GraphNode):
    """Judges one episode from the true states."""

    def __init__(self, **kwargs) -> None:
        super().__init__('episode_monitor', **kwargs)
        params = declare(self, PARAMS)
        self._setup = setup = load_section(params['episode_file'], 'monitor', MonitorSetup)
        self._result_file = params['result_file']
        self._task = get_task(setup.task)
        self._servicer = ServicerModel(setup.servicer)
        self._names = self._servicer.joint_names
        self._sample_ns = round(setup.period * 1e9)
        self._check_ns = round(setup.check_period * 1e9)
        self._end_ns = round(setup.duration * 1e9)
        self._next_sample = self._sample_ns
        self._next_check = 0
        # A plant with a ball-jointed payload also sends the joint's quaternion (paper 001).
        self._ball = self._servicer.layout.payload_q is not None
        self._join = StampJoin(('ee', 'base', 'joints', 'goal', *(('payload',) * self._ball)))
        self._series: list[tuple[float, ...]] = []
        self._columns: tuple[str, ...] = ()          # the task's extra error columns
        self._inside: list[bool] = []
        self._min_sv = math.inf
        self._clearance = (ClearanceMonitor(setup.servicer, setup.shape) if setup.clearance
                           else None)
        # the inputs of a check tick (the clearance places the target from the goal)
        self._check_keys = ('joints', 'base', 'payload', *(('goal',) * setup.clearance))
        self._verdict: Verdict | None = None
        self._rejections = self.rejections
        self._status = T.publisher(self, T.STATUS)
        self._failures: dict[int, float] = {}      # joint -> first sample reported locked, s
        self._watched: tuple[str, ...] = tuple(params['watch_nodes'])
        self._beats: dict[str, float] = {}          # node -> monotonic s of its last alive
        self._appeared: dict[str, float] = {}       # unheard node -> monotonic s it came
        self._heard: float | None = None            # monotonic s of the last input
        self._started: float | None = None          # monotonic s of the first input
        self._alive_timeout = params['alive_timeout']
        self._silence_timeout = params['silence_timeout']
        self._watch_period = min(0.5, self._alive_timeout / 4, self._silence_timeout / 4)
        self._last_watch = time.monotonic()
        if self._watched:
            self.create_timer(self._watch_period, self._on_watch_timer,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        subscribe_by_stamp(self, T.JOINT_HEALTH,
                           lambda ns: self._verdict is None and ns % self._sample_ns == 0,
                           self._on_health)
        trusted = TrustedInputs(self, self._rejections)     # its own messages only
        for name in self._watched:
            trusted.subscription(T.alive(name), lambda _msg, name=name: self._on_alive(name))
        for key, topic, parse in (
                ('ee', T.EE_POSE, lambda m, name: se3_from_pose(m.pose, name)),
                ('base', T.BASE_ODOM, lambda m, name: odometry_arrays(m, name)[0]),
                ('joints', T.JOINT_STATES,
                 lambda m, name: joint_state_arrays(m, self._names, name)[0]),
                ('goal', T.GRASP_POSE, lambda m, name: se3_from_pose(m.pose, name)),
                *((('payload', T.PAYLOAD_ODOM, lambda m, name: odometry_arrays(m, name)[0][3:]),)
                  * self._ball)):
            subscribe_by_stamp(self, topic, partial(self._wanted, key),
                               partial(self._keep, key, topic.name, parse))

    # --- inputs: keep only the ticks that are judged ---------------------------------------
    def _wanted(self, key: str, ns: int) -> bool:
        """A tick this input is judged at, not judged yet (the rest is never deserialised)."""
        self._heard = time.monotonic()
        if self._started is None:
            self._started = self._heard
        if self._verdict is not None:
            return False
        sample = key != 'joints' and ns % self._sample_ns == 0 and ns >= self._next_sample
        check = (key in self._check_keys and ns % self._check_ns == 0
                 and ns >= self._next_check)
        return sample or check

    def _keep(self, key: str, topic: str, parse, msg: object, ns: int) -> None:
        try:
            value = parse(msg, topic)
            if ns > self._end_ns:
                raise MessageRejected('stamp', f'{topic}: stamp {ns} ns is past the end of '
                                      f'the episode, {self._end_ns} ns')
        except MessageRejected as error:
            self._rejections.reject(topic, error)
            return
        if self._join.put(key, ns, value):   # a flood of future stamps: the farthest went
            self._rejections.reject(topic, MessageRejected(
                'full', f'{topic}: {len(self._join)} ticks wait already'))
        self._run()

    def _on_health(self, msg: DiagnosticArray, ns: int) -> None:
        try:
            failed = failed_joints(msg, self._names, T.JOINT_HEALTH.name)
        except MessageRejected as error:
            self._rejections.reject(T.JOINT_HEALTH.name, error)
            return
        for joint in failed:
            if joint not in self._failures or ns / 1e9 < self._failures[joint]:
                self._failures[joint] = seconds_from_ns(ns)

    @property
    def _failures_text(self) -> str:
        """``'5@120.00'`` per failed joint, by time ('' when all are healthy)."""
        return ' '.join(f'{joint}@{t:.2f}' for joint, t in
                        sorted(self._failures.items(), key=lambda item: item[1]))

    def _on_alive(self, name: str) -> None:
        """Time ``name``'s message; log the first (one line a node: a fault trial shows whether
        the victim was ever heard from)."""
        if name not in self._beats:
            self.get_logger().info(f'{name} alive')
        self._beats[name] = time.monotonic()

    def _on_watch_timer(self) -> None:
        """Name a watched node lost whose alive messages stopped, or that died before its first
        one came, by the graph's silence (the module's rules)."""
        now = time.monotonic()
        late, self._last_watch = now - self._last_watch > 2 * self._watch_period, now
        if self._verdict is not None or late:
            return
        for name in self._watched:          # when each unheard node came on the graph
            if name not in self._beats and self.count_publishers(T.alive(name).name):
                self._appeared.setdefault(name, now)
        if self._started is None or self._heard is None:
            return
        # Timed from the episode's first input at the earliest: a start-up stall is no loss.
        stopped = sorted((beat, name) for name, beat in self._beats.items()
                         if now - max(beat, self._started) > self._alive_timeout)
        if stopped:
            self._lost(stopped[0][1], f'no alive message for {self._alive_timeout:g} s')
            return
        silent, long = now - self._heard, UNHEARD_SILENCE * self._silence_timeout
        if PLANT in self._watched and PLANT not in self._beats and silent > self._silence_timeout:
            self._lost(PLANT, f'no input for {self._silence_timeout:g} s, never heard from')
            return
        # On the graph through the whole silence: not a node still starting (the guidance
        # imports torch for seconds while a lockstep graph waits for it).
        lost = [name for name, came in self._appeared.items()
                if name not in self._beats and silent > long and now - came > long]
        if lost:
            self._lost(lost[0], f'no input for {long:g} s, the node on the graph, never heard '
                       'from')

    def _lost(self, name: str, why: str) -> None:
        self.get_logger().error(f'lost node {name} ({why})')
        self._finish(False, cause=f'lost_node:{name}')

    # --- judging, tick by tick in time order -----------------------------------------------
    def _run(self) -> None:
        while self._verdict is None:
            ns = min(self._next_sample, self._next_check)
            is_sample, is_check = ns == self._next_sample, ns == self._next_check
            goal = is_sample or (is_check and self._clearance is not None)
            names = ('base', *(('ee',) if is_sample else ()), *(('goal',) if goal else ()),
                     *(('joints',) if is_check else ()), *(('payload',) * self._ball))
            inputs = self._join.take(ns, names)
            if inputs is None:
                return
            got = dict(zip(names, inputs, strict=True))
            if is_sample:
                self._sample(ns, got['base'], got['ee'], got['goal'], got.get('payload'))
                self._next_sample += self._sample_ns
            singular = False
            if is_check:
                q = np.concatenate((got['base'], got['joints'], got.get('payload', ())))
                sigma = float(self._servicer.gjm_singular_values(q)[-1])
                self._min_sv = min(self._min_sv, sigma)
                singular = sigma < self._setup.min_singular_value
                if self._clearance is not None:
                    self._clearance.check(q, got['goal'])
                self._next_check += self._check_ns
            if singular or ns >= self._end_ns:
                self._finish(singular)

    def _sample(self, ns: int, base_xyzquat: np.ndarray, ee: pin.SE3, goal: pin.SE3,
                payload_quaternion: np.ndarray | None) -> None:
        rotation = pin.Quaternion(base_xyzquat[3:7]).toRotationMatrix()
        if payload_quaternion is None:
            errors = self._task.errors(rotation, ee, goal)
        else:
            errors = self._task.errors(
                rotation, ee, goal,
                payload_rotation=pin.Quaternion(payload_quaternion).toRotationMatrix())
        inside = self._setup.thresholds.inside(errors)
        t = seconds_from_ns(ns)
        self._columns = errors._fields[4:]
        self._series.append((t, errors.along, errors.across, errors.attitude, *errors[4:]))
        self._inside.append(inside)
        self._publish(DiagnosticStatus.OK, 'running', {
            't': t, 'along': errors.along, 'across': errors.across,
            'attitude_deg': math.degrees(errors.attitude), 'inside': inside,
            'min_singular_value': self._min_sv, 'failures': self._failures_text,
            **self._clearance_values})

    @property
    def _clearance_values(self) -> dict[str, object]:
        """The smallest clearance so far and its pair (none where it is not measured)."""
        if self._clearance is None:
            return {}
        smallest = self._clearance.smallest
        return {'min_clearance': smallest.distance, 'closest_pair': smallest.pair}

    def _finish(self, singular: bool, cause: str = '') -> None:
        """Judge the series; ``cause`` overrides the verdict's (a lost node)."""
        series = np.array(self._series).reshape(-1, 4 + len(self._columns))
        verdict = evaluate(series[:, 0], self._inside, self._setup.period,
                           self._setup.thresholds.hold_time, singular)
        if cause:
            verdict = replace(verdict, success=False, cause=cause)
        self._verdict = verdict
        summary = {'success': verdict.success, 'first_entry': verdict.first_entry,
                   'longest_inside': verdict.longest_inside, 'cause': verdict.cause,
                   'min_singular_value': self._min_sv, 'stopped_singular': singular,
                   'failures': self._failures_text, **self._clearance_values}
        if self._result_file:       # write then rename: readers never see half a file
            path = Path(self._result_file)
            partial = path.with_name(path.name + '.partial')
            partial.write_text(json.dumps({
                **summary, 't': series[:, 0].tolist(), 'along': series[:, 1].tolist(),
                'across': series[:, 2].tolist(), 'attitude': series[:, 3].tolist(),
                **{name: series[:, 4 + i].tolist() for i, name in enumerate(self._columns)}}))
            partial.replace(path)
        level = DiagnosticStatus.OK if verdict.success else DiagnosticStatus.ERROR
        self._publish(level, 'verdict: ' + ('success' if verdict.success
                                            else f'failure ({verdict.cause})'), summary)
        self.get_logger().info(f'episode over: {summary}')

    def _publish(self, level: bytes, message: str, values: dict[str, object]) -> None:
        status = DiagnosticStatus(level=level, name='episode_monitor', message=message,
                                  hardware_id='spacegnc')
        status.values = [KeyValue(key=key, value=str(value)) for key, value in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._status.publish(array)


def main(args: list[str] | None = None) -> None:
    run(EpisodeMonitorNode, 'episode_monitor', args)
