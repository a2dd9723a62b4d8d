"""plant_sim: the true servicer as a node; the graph's clock.

Lockstep (default): publish the states of tick k (and ``/clock`` every ``clock_period``), then
integrate to k+1 only when the joint effort and base wrench stamped k have both arrived, so an
episode is deterministic and runs as fast as the graph answers. Realtime: tick on the wall clock
at the control rate, holding the newest effort (zero-order hold) for at most ``deadline_ticks``.

Either way, a controller that stops answering (no efforts for ``effort_timeout`` wall seconds in
lockstep, past the deadline in realtime) sends the plant to a safe hold: arm brakes on, base
wrench zero, said on ``episode/status``. Efforts with a wrong stamp, NaN, wrong sizes or unknown
joints are rejected and counted; the plant never integrates them.

Hostile input (``RELIABILITY.md``): efforts are taken from ``ctc_controller`` only and status
from ``episode_monitor`` only (:mod:`spacegnc_util.ros.trusted`; the rest is counted as
``rejected.untrusted``). Efforts past the actuator limits are clipped to them, as real
actuators do, and counted (``saturated.joint_torque``, ``.base_force``, ``.base_torque``): the
joints' from the URDF (the controller clips to them too), the base's from the episode file's
controller section (``max_base_force``, ``max_base_torque``; none without one). A step the core
refuses (its ``ValueError``: the state is kept) is counted (``rejected.diverged``) and the tick
runs with the actuators off; the node never dies of its input.

Joint failures (paper 002) are the plant section's ``config.locks`` (joint, time): the brake
bites unannounced to the controller, and ``servicer/joint_health`` says with every tick's state
which joints are locked (:mod:`spacegnc_util.ros.joint_health`), for failure-aware guidance and
the monitor.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from spacegnc_util.core.dataclass_io import read_yaml
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    MessageRejected,
    joint_effort_arrays,
    joint_state_msg,
    ns_from_stamp,
    odometry_msg,
    pose_stamped_msg,
    stamp_from_ns,
    wrench_array,
)
from spacegnc_util.ros.episode_file import load_section
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.joint_health import joint_health_msg, stamped
from spacegnc_util.ros.node_main import run
from spacegnc_util.ros.params import Param, declare
from spacegnc_util.ros.recorder_gate import recorder_listens
from spacegnc_util.ros.trusted import TrustedInputs

from .core.plant import PlantSetup
from .core.visuals import ServicerVisuals
from .core.watchdog import EffortWatchdog
from .ros.markers import marker_array

PARAMS = (
    Param('episode_file', '', 'episode YAML written by spacegnc launch (plant section)'),
    Param('mode', 'lockstep', 'lockstep: step when the efforts of the tick arrive; realtime: '
          'tick on the wall clock with a zero-order hold', choices=('lockstep', 'realtime')),
    Param('start_delay', 0.5, 'wall seconds to wait after the controller is discovered before '
          'publishing tick 0 (DDS discovery of the other subscribers)', 0.0, 10.0),
    Param('min_subscribers', 0, 'tick 0 waits until servicer/joint_states has this many '
          'subscribers (navigation, monitor, recorder: nothing of the episode is missed)', 0, 100),
    Param('recorder', '', 'tick 0 waits until the node of this name subscribes to every topic '
          'that has a publisher (the launcher names its recorder; "" = none)'),
    Param('max_lead', 0.0, 'lockstep: sim seconds the plant may run ahead of the last sample '
          'the monitor judged, so that no listener falls behind the history (0: off)',
          0.0, 100.0),
    Param('effort_timeout', 10.0, 'lockstep: wall seconds without the efforts of the current '
          'tick before the controller counts as lost (armed by the first effort; above the '
          'seconds DDS takes to send a late-joining recorder the history of a topic)', 0.1, 600.0),
    Param('deadline_ticks', 3, 'realtime: ticks an effort is held before the controller counts '
          'as lost', 1, 100),
    Param('clock_period', 0.1, 'sim seconds between two /clock messages, a multiple of the '
          'control period (gazebo_ros publishes at 10 Hz too): every sim-time node handles each '
          'one, and lockstep nodes go by message stamps', 0.0, 10.0),
    Param('marker_period', 0.1, 'sim seconds between two servicer/markers scenes (0: none)',
          0.0, 100.0),
    Param('stats_file', '', 'JSON file for state-to-effort latencies, deadline misses and the '
          'safe hold (its tick, and the last tick an effort came for), written at shutdown '
          '("" = none)'),
)


def base_limits(episode_file: str) -> np.ndarray | None:
    """(6,) per-axis limits of the base actuators, ``[force] * 3 + [torque] * 3`` (N, N m): the
    episode file's ``controller.config.max_base_force`` and ``max_base_torque`` (the thrusters
    the controller saturates at); ``None`` when the file has no controller section."""
    data = read_yaml(episode_file, 'episode_file')
    section = data.get('controller') if isinstance(data, dict) else None
    if section is None:
        return None
    config = section.get('config', {}) if isinstance(section, dict) else None
    limits = []
    for key in ('max_base_force', 'max_base_torque'):
        value = config.get(key) if isinstance(config, dict) else None
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value) or value <= 0:
            raise ValueError(f'episode_file: {Path(episode_file).name}:controller.config.{key}:'
                             f' expected a positive number, got {value!r}')
        limits += [float(value)] * 3
    return np.array(limits)


def _sim_seconds(text: str) -> float:
    """The monitor's ``t``: ``nan`` if it is no finite number, ``stamp`` if it is no sim time
    (negative, or past the 2^31 s a stamp holds: 1e300 s overflowed to an integer of ns and
    killed the plant; found by ``tests/fuzz.py``)."""
    try:
        seconds = float(text)
    except ValueError:
        seconds = math.nan
    if not math.isfinite(seconds):
        raise MessageRejected('nan', f'{T.STATUS.name}: t of the monitor is {text[:40]!r}')
    if not 0 <= seconds < 2 ** 31:
        raise MessageRejected('stamp', f'{T.STATUS.name}: t of the monitor is {seconds:g} s')
    return seconds


def _is_monitors(msg: DiagnosticArray) -> bool:
    return any(status.name == 'episode_monitor' for status in msg.status)


class PlantSimNode(GraphNode):
    """True servicer dynamics; publishes the clock and the true states."""

    def __init__(self, **kwargs) -> None:
        super().__init__('plant_sim', **kwargs)
        params = declare(self, PARAMS)
        setup = load_section(params['episode_file'], 'plant', PlantSetup)
        self._plant = setup.build()
        servicer = self._plant.servicer
        self._names = servicer.joint_names
        self._dt_ns = round(setup.config.dt * 1e9)
        self._last_tick = (round(setup.duration / setup.config.dt) if setup.duration > 0
                           else None)
        self._realtime = params['mode'] == 'realtime'
        self._effort_timeout = params['effort_timeout']
        self._stats_file = params['stats_file']
        self._watchdog = EffortWatchdog(params['deadline_ticks'])
        self._tick = 0
        self._joint: np.ndarray | None = None
        self._wrench: np.ndarray | None = None
        self._joint_tick = self._wrench_tick = -1
        self._hold = False
        self._hold_tick: int | None = None          # the tick the safe hold began
        self._last_effort_tick = -1                 # the newest tick a joint effort was for
        self._halted = False
        self._started = False
        self._published_at: dict[int, float] = {}
        self._tick_time = 0.0                       # wall time the current tick went out
        self._latencies: list[float] = []
        self._missed: list[int] = []               # realtime: ticks whose effort was late
        self._rejections = self.rejections
        self._joint_limits = self._plant.servicer.effort_limits
        self._base_limits = base_limits(params['episode_file'])
        trusted = TrustedInputs(self, self._rejections)
        self._clock_out = T.publisher(self, T.CLOCK)
        self._joint_states = T.publisher(self, T.JOINT_STATES)
        self._base_odom = T.publisher(self, T.BASE_ODOM)
        self._ee_pose = T.publisher(self, T.EE_POSE)
        self._payload_odom = (T.publisher(self, T.PAYLOAD_ODOM)
                              if servicer.layout.payload_q is not None else None)
        self._joint_health = T.publisher(self, T.JOINT_HEALTH)
        self._failed: tuple[int, ...] | None = None      # the health last built
        self._clock_ticks = max(1, round(params['clock_period'] * 1e9 / self._dt_ns))
        self._marker_ticks = round(params['marker_period'] * 1e9 / self._dt_ns)
        if self._marker_ticks:
            self._visuals = ServicerVisuals(servicer)
            self._markers = T.publisher(self, T.SERVICER_MARKERS)
        trusted.subscription(T.JOINT_EFFORT, self._on_joint_effort)
        trusted.subscription(T.BASE_WRENCH, self._on_base_wrench)
        self._verdict_seen = False
        self._max_lead_ns = round(params['max_lead'] * 1e9)
        self._monitor_ns = 0
        trusted.subscription(T.STATUS, self._on_status, publisher='episode_monitor',
                             claims=_is_monitors)
        self._start_delay = params['start_delay']
        self._min_subscribers = params['min_subscribers']
        self._recorder = params['recorder']
        self._waited = 0.0
        self._start_timer = self.create_timer(0.05, self._on_start_timer)
        self._tick_timer = None

    @property
    def _now_ns(self) -> int:
        return self._tick * self._dt_ns

    # --- start ---------------------------------------------------------------------------
    def _on_start_timer(self) -> None:
        """Tick 0 goes out once the controller talks and the state's listeners are there."""
        if (not self._controller_publishes()
                or self.count_subscribers(T.JOINT_STATES.name) < self._min_subscribers
                or not recorder_listens(self, self._recorder)):
            return
        self._waited += 0.05
        if self._waited < self._start_delay:
            return
        self._start_timer.cancel()
        self._started = True
        self.get_logger().info(f'{"realtime" if self._realtime else "lockstep"} start: '
                               f'{len(self._names)} joints, dt {self._dt_ns / 1e6:g} ms')
        self._publish_state()
        period = self._dt_ns / 1e9 if self._realtime else 0.1
        self._tick_timer = self.create_timer(period, self._on_tick_timer)

    def _controller_publishes(self) -> bool:
        """The controller's effort publisher is on the graph (not just anyone's)."""
        return any(endpoint.node_name == T.JOINT_EFFORT.publisher
                   for endpoint in self.get_publishers_info_by_topic(T.JOINT_EFFORT.name))

    def _on_status(self, msg: DiagnosticArray) -> None:
        """The monitor's progress paces lockstep; its verdict ends the episode (the plant stops
        stepping and the graph falls quiet). Only the monitor's status gets here."""
        for status in msg.status:
            if status.name != 'episode_monitor':
                continue
            if status.message.startswith('verdict') and not self._verdict_seen:
                self._verdict_seen = True
                self.get_logger().info(f'episode over at t = {self._now_ns / 1e9:.2f} s '
                                       f'({status.message}): stepping stops')
            judged = next((v.value for v in status.values if v.key == 't'), None)
            if judged is not None:
                try:
                    seconds = _sim_seconds(judged)
                except MessageRejected as error:
                    self._rejections.reject(T.STATUS.name, error)
                    continue
                self._monitor_ns = max(self._monitor_ns, round(seconds * 1e9))
                if not self._realtime:
                    self._step_if_complete()

    # --- efforts in ------------------------------------------------------------------------
    def _on_joint_effort(self, msg: JointState) -> None:
        try:
            tick = self._effort_tick(msg.header.stamp, self._joint_tick, T.JOINT_EFFORT.name)
            joint = joint_effort_arrays(msg, self._names)
        except MessageRejected as error:
            self._rejections.reject(T.JOINT_EFFORT.name, error)
            return
        self._joint = self._saturate(T.JOINT_EFFORT.name, 'joint_torque', joint,
                                     self._joint_limits)
        self._joint_tick = tick
        self._last_effort_tick = max(self._last_effort_tick, tick)
        self._watchdog.fed(tick)
        sent = self._published_at.pop(tick, None)
        if sent is not None:
            self._latencies.append(time.perf_counter() - sent)
        if not self._realtime:
            self._step_if_complete()

    def _on_base_wrench(self, msg: WrenchStamped) -> None:
        try:
            tick = self._effort_tick(msg.header.stamp, self._wrench_tick, T.BASE_WRENCH.name)
            wrench = wrench_array(msg)
        except MessageRejected as error:
            self._rejections.reject(T.BASE_WRENCH.name, error)
            return
        if self._base_limits is not None:
            wrench[:3] = self._saturate(T.BASE_WRENCH.name, 'base_force', wrench[:3],
                                        self._base_limits[:3])
            wrench[3:] = self._saturate(T.BASE_WRENCH.name, 'base_torque', wrench[3:],
                                        self._base_limits[3:])
        self._wrench = wrench
        self._wrench_tick = tick
        if not self._realtime:
            self._step_if_complete()

    def _saturate(self, topic: str, kind: str, values: np.ndarray,
                  limits: np.ndarray) -> np.ndarray:
        """``values`` clipped to ``+-limits``; counted when that changed any (within the limits
        they are returned as they are: a controller that clips to them is never touched)."""
        if np.all(np.abs(values) <= limits):
            return values
        self._rejections.saturate(topic, kind, f'{values.tolist()} beyond +-{limits.tolist()}')
        return np.clip(values, -limits, limits)

    def _effort_tick(self, stamp: object, last: int, topic: str) -> int:
        """The tick an effort is for: the current one in lockstep; in realtime any tick not
        older than the last accepted and not in the future."""
        ns = ns_from_stamp(stamp)
        tick, rest = divmod(ns, self._dt_ns)
        ok = self._started and rest == 0 and (
            tick == self._tick if not self._realtime else last < tick <= self._tick)
        if not ok:
            raise MessageRejected('stamp', f'{topic}: stamp {ns} ns does not belong to tick '
                                  f'{self._now_ns} ns')
        return tick

    # --- stepping --------------------------------------------------------------------------
    def _step_if_complete(self) -> None:
        if self._hold or not self._efforts_in:
            return
        if self._max_lead_ns and self._now_ns - self._monitor_ns > self._max_lead_ns:
            return                    # the monitor's next status steps it
        self._step(self._joint, self._wrench)

    @property
    def _efforts_in(self) -> bool:
        return self._joint_tick == self._tick and self._wrench_tick == self._tick

    def _on_tick_timer(self) -> None:
        if self._realtime:
            if not self._hold and self._watchdog.expired(self._tick):
                self._enter_safe_hold(f'no effort for more than {self._watchdog.deadline_ticks}'
                                      ' ticks')
            if self._joint_tick != self._tick and not self._hold:
                self._missed.append(self._tick)
            if self._hold or self._joint is None or self._wrench is None:
                self._step(np.zeros(len(self._names)), np.zeros(6))
            else:
                self._step(self._joint, self._wrench)
        elif self._hold:
            self._step(np.zeros(len(self._names)), np.zeros(6))
        elif (self._joint_tick >= 0 and not self._finished       # armed by the first effort
              and not self._efforts_in
              and time.perf_counter() - self._tick_time > self._effort_timeout):
            self._enter_safe_hold(f'no effort for tick {self._tick} in '
                                  f'{self._effort_timeout:g} s')
            self._tick_timer.cancel()
            self._tick_timer = self.create_timer(self._dt_ns / 1e9, self._on_tick_timer)

    def _enter_safe_hold(self, reason: str) -> None:
        """Brakes on every arm joint, base wrench zero, and say so."""
        self._hold = True
        self._hold_tick = self._tick
        for joint in range(1, len(self._names) + 1):
            self._plant.lock_joint(joint, failure=False)
        message = f'safe hold at t = {self._now_ns / 1e9:.2f} s: controller lost ({reason})'
        self.get_logger().error(message)
        self._rejections.publish(DiagnosticStatus.WARN, message)

    @property
    def _finished(self) -> bool:
        return self._verdict_seen or self._halted or (self._last_tick is not None
                                                      and self._tick >= self._last_tick)

    def _step(self, joint: np.ndarray, wrench: np.ndarray) -> None:
        if self._finished:
            return
        try:
            self._plant.step(joint, wrench)
        except ValueError as error:           # the core kept its state
            self._rejections.reject(T.JOINT_EFFORT.name, MessageRejected(
                'diverged', f'{error} (efforts {joint.tolist()}, {wrench.tolist()}): the '
                'tick runs with the actuators off'))
            try:
                self._plant.step(np.zeros(len(self._names)), np.zeros(6))
            except ValueError as again:
                self._halt(f'the state cannot be integrated even without effort: {again}')
                return
        self._tick += 1
        self._publish_state()

    def _halt(self, reason: str) -> None:
        """Stop stepping for good (the state is kept), and say so; the node stays up."""
        self._hold = self._halted = True
        if self._tick_timer is not None:
            self._tick_timer.cancel()
        message = f'plant halted at t = {self._now_ns / 1e9:.2f} s: {reason}'
        self.get_logger().error(message)
        self._rejections.publish(DiagnosticStatus.ERROR, message)

    def _publish_state(self) -> None:
        ns = self._now_ns
        stamp = stamp_from_ns(ns)
        plant = self._plant
        q, v = plant.q, plant.v
        arm_q, arm_v = plant.servicer.layout.arm_q, plant.servicer.layout.arm_v
        if self._tick % self._clock_ticks == 0:
            self._clock_out.publish(Clock(clock=stamp))
        self._joint_states.publish(joint_state_msg(ns, self._names, q[arm_q], v[arm_v]))
        self._base_odom.publish(odometry_msg(ns, 'world', 'base_link', q[:7], v[:6]))
        self._ee_pose.publish(pose_stamped_msg(ns, 'world', plant.servicer.ee_placement(q)))
        if self._payload_odom is not None:
            ball_q, ball_v = plant.servicer.layout.payload_q, plant.servicer.layout.payload_v
            self._payload_odom.publish(odometry_msg(
                ns, 'ee', 'payload', np.concatenate((np.zeros(3), q[ball_q])),
                np.concatenate((np.zeros(3), v[ball_v]))))
        failed = plant.failed_joints
        if failed != self._failed:
            if failed:
                self.get_logger().warn(f'joints {list(failed)} locked at t = {ns / 1e9:.2f} s')
            self._failed, self._health = failed, joint_health_msg(self._names, failed)
        self._joint_health.publish(stamped(self._health, ns))
        if self._marker_ticks and self._tick % self._marker_ticks == 0:
            self._markers.publish(marker_array(ns, 'world', 'servicer', self._visuals.shapes(q),
                                               (0.75, 0.75, 0.8, 1.0)))
        self._tick_time = self._published_at[self._tick] = time.perf_counter()
        if len(self._published_at) > 1000:            # efforts that never came
            self._published_at.pop(next(iter(self._published_at)))

    def destroy_node(self) -> None:
        if self._stats_file:
            Path(self._stats_file).write_text(json.dumps({
                'ticks': self._tick, 'latencies_s': self._latencies,
                'deadline_misses': len(self._missed), 'missed_ticks': self._missed,
                'safe_hold': self._hold, 'safe_hold_tick': self._hold_tick,
                'last_effort_tick': self._last_effort_tick}))
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    run(PlantSimNode, 'plant_sim', args)
