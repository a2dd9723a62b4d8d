"""The transport floor of the lockstep graph: its processes, topics, message types and QoS with
every core replaced by a pass-through.

What ``benchmarks/graph_episode.py`` measures minus the physics, navigation models, computed
torque, guidance and judging: the price of rclpy's Python executor and Fast DDS on loopback for
the episode's traffic. Two shapes, each run ``--repeats`` times for ``--ticks`` ticks:

- ``ring``: one process publishes a JointState stamped k, a second answers with a JointState
  stamped k, and the first sends k+1 on receiving it: two hops a tick, one message each (the
  bare ping-pong);
- ``graph``: the episode's six nodes (the recorder excluded) and topics. ``plant`` publishes the
  servicer's three states (``/clock`` every 10th tick) and steps when both efforts of the tick
  are in; ``target`` answers ``/clock`` with the target's odometry and grasp pose; ``nav``
  republishes each state on ``nav/``; ``ctc`` publishes both efforts once the two navigation
  states of the tick (and, every 30th tick, guidance's set-point) are in; ``guidance`` reads the
  stamps of the navigation states and publishes a JointTrajectory every 30th tick; ``monitor``
  reads the stamps of the true states and publishes ``episode/status`` every 10th tick.

Prints, with the machine, the median ticks per second and the real-time factor at 100 Hz.
``--rt-priority N`` runs the processes under SCHED_FIFO as ``spacegnc launch --rt-priority``
does (plant, nav and ctc, or both ring ends, at N; the others at N - 10).

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/graph_floor.py
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from datetime import datetime

import numpy as np
import pinocchio as pin
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from machine import describe
from rclpy.executors import ExternalShutdownException
from rosgraph_msgs.msg import Clock
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    joint_state_msg,
    ns_from_stamp,
    odometry_msg,
    pose_stamped_msg,
    segment_msg,
    stamp_from_ns,
    wrench_msg,
)
from spacegnc_util.ros.graph_node import GraphNode
from spacegnc_util.ros.stamp_filter import stamp_ns_from_cdr

DT_NS = 10_000_000                     # 100 Hz
CLOCK_TICKS, SETPOINT_TICKS = 10, 30
NAMES = [f'joint_{i}' for i in range(1, 8)]
ZEROS = np.zeros(7)
POSE = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


class Finished(Exception):
    """The plant's last tick is in."""


class Plant(GraphNode):
    """Publishes tick k's states; steps when the efforts of tick k are in; ``ticks`` then exit."""

    def __init__(self, ticks: int, ring: bool) -> None:
        super().__init__('plant_sim')
        self._ticks, self._ring, self._tick = ticks, ring, 0
        self._efforts: dict[str, int] = {}
        self.start = self.end = 0.0
        self._joints = T.publisher(self, T.JOINT_STATES)
        inputs = [T.JOINT_EFFORT]
        if not ring:
            self._clock_out = T.publisher(self, T.CLOCK)
            self._odom = T.publisher(self, T.BASE_ODOM)
            self._ee = T.publisher(self, T.EE_POSE)
            inputs.append(T.BASE_WRENCH)
            T.subscription(self, T.STATUS, lambda _m: None)
        for topic in inputs:
            T.subscription(self, topic, self._effort_in(topic.name))
        self._expected = len(inputs)
        self._timer = self.create_timer(0.05, self._begin)

    def _begin(self) -> None:
        subscribers = 1 if self._ring else 2          # the echo; or nav and the monitor
        if self.count_subscribers(T.JOINT_STATES.name) < subscribers or (
                self.count_publishers(T.JOINT_EFFORT.name) == 0):
            return
        self._timer.cancel()
        time.sleep(0.5)                               # the rest of discovery
        self.start = time.perf_counter()
        self._publish()

    def _effort_in(self, topic: str) -> Callable[[object], None]:
        def on_effort(msg) -> None:
            self._efforts[topic] = ns_from_stamp(msg.header.stamp)
            if len(self._efforts) == self._expected and all(
                    ns == self._tick * DT_NS for ns in self._efforts.values()):
                self._efforts.clear()
                self._tick += 1
                if self._tick == self._ticks:
                    self.end = time.perf_counter()
                    raise Finished
                self._publish()
        return on_effort

    def _publish(self) -> None:
        ns = self._tick * DT_NS
        if not self._ring and self._tick % CLOCK_TICKS == 0:
            self._clock_out.publish(Clock(clock=stamp_from_ns(ns)))
        self._joints.publish(joint_state_msg(ns, NAMES, ZEROS, ZEROS))
        if not self._ring:
            self._odom.publish(odometry_msg(ns, 'world', 'base', POSE, np.zeros(6)))
            self._ee.publish(pose_stamped_msg(ns, 'world', pin.SE3.Identity()))


class Echo(GraphNode):
    """The ring's other end: a JointState back for every one in."""

    def __init__(self) -> None:
        super().__init__('ctc_controller')
        out = T.publisher(self, T.JOINT_EFFORT)
        T.subscription(
            self, T.JOINT_STATES,
            lambda m: out.publish(joint_state_msg(ns_from_stamp(m.header.stamp), NAMES, [], [],
                                                  ZEROS)))


class Target(GraphNode):
    def __init__(self) -> None:
        super().__init__('target_sim')
        odom = T.publisher(self, T.TARGET_ODOM)
        goal = T.publisher(self, T.GRASP_POSE)

        def on_clock(msg: Clock) -> None:
            ns = ns_from_stamp(msg.clock)
            odom.publish(odometry_msg(ns, 'world', 'target', POSE, np.zeros(6)))
            goal.publish(pose_stamped_msg(ns, 'world', pin.SE3.Identity()))
        T.subscription(self, T.CLOCK, on_clock)


class Nav(GraphNode):
    """Every state republished on ``nav/`` (a copy, like perfect navigation)."""

    def __init__(self) -> None:
        super().__init__('nav_noise')
        for topic in (T.JOINT_STATES, T.BASE_ODOM, T.TARGET_ODOM, T.GRASP_POSE):
            out = T.publisher(self, T.measured(topic))
            T.subscription(self, topic, out.publish)


class Ctc(GraphNode):
    """Both efforts of tick k once its two navigation states (and set-point) are in."""

    def __init__(self) -> None:
        super().__init__('ctc_controller')
        self._seen: dict[int, int] = {}
        self._effort = T.publisher(self, T.JOINT_EFFORT)
        self._wrench = T.publisher(self, T.BASE_WRENCH)
        for topic in (T.NAV_JOINT_STATES, T.NAV_BASE_ODOM, T.SETPOINT):
            T.subscription(self, topic, lambda m: self._input(ns_from_stamp(m.header.stamp)))

    def _input(self, ns: int) -> None:
        self._seen[ns] = self._seen.get(ns, 0) + 1
        needed = 3 if (ns // DT_NS) % SETPOINT_TICKS == 0 else 2
        if self._seen[ns] == needed:
            del self._seen[ns]
            self._effort.publish(joint_state_msg(ns, NAMES, [], [], ZEROS))
            self._wrench.publish(wrench_msg(ns, 'base', np.zeros(6)))


class Guidance(GraphNode):
    """Reads the stamps of the navigation states; a set-point every 30th tick."""

    def __init__(self) -> None:
        super().__init__('guidance')
        out = T.publisher(self, T.SETPOINT)

        def on_joints(data: bytes) -> None:
            ns = stamp_ns_from_cdr(data)
            if (ns // DT_NS) % SETPOINT_TICKS == 0:
                out.publish(segment_msg(ns, NAMES, ZEROS, ZEROS, ZEROS))
        T.subscription(self, T.NAV_JOINT_STATES, on_joints, raw=True)
        T.subscription(self, T.NAV_BASE_ODOM, stamp_ns_from_cdr, raw=True)


class Monitor(GraphNode):
    """Reads the stamps of the true states; a status every 10th tick."""

    def __init__(self) -> None:
        super().__init__('episode_monitor')
        out = T.publisher(self, T.STATUS)

        def on_ee(data: bytes) -> None:
            ns = stamp_ns_from_cdr(data)
            if (ns // DT_NS) % CLOCK_TICKS == 0:
                status = DiagnosticStatus(name='episode_monitor', message='running',
                                          values=[KeyValue(key='t', value=str(ns / 1e9))])
                out.publish(DiagnosticArray(status=[status]))
        T.subscription(self, T.EE_POSE, on_ee, raw=True)
        for topic in (T.JOINT_STATES, T.BASE_ODOM, T.GRASP_POSE):
            T.subscription(self, topic, stamp_ns_from_cdr, raw=True)


ROLES = {'echo': Echo, 'target': Target, 'nav': Nav, 'ctc': Ctc, 'guidance': Guidance,
         'monitor': Monitor}
SHAPES = {'ring': ('echo',), 'graph': ('target', 'nav', 'ctc', 'guidance', 'monitor')}


def serve(role: str) -> None:
    """One helper process: spin until terminated."""
    rclpy.init()
    node = ROLES[role]()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


def run_plant(shape: str, ticks: int) -> float:
    """Ticks per second, first tick to last."""
    rclpy.init()
    plant = Plant(ticks, shape == 'ring')
    try:
        rclpy.spin(plant)
    except Finished:
        pass
    finally:
        rclpy.try_shutdown()
    return ticks / (plant.end - plant.start)


LOOP = ('echo', 'nav', 'ctc')          # with the plant: the roles on the tick's critical path


def measure(shape: str, ticks: int, rt_priority: int = 0) -> float:
    """One run: every node in its own process on a private domain."""
    env = {**os.environ, 'ROS_DOMAIN_ID': str(random.randint(150, 230))}

    def command(*args: str, loop: bool = True) -> list[str]:
        line = [sys.executable, __file__, *args]
        if rt_priority:
            line = ['chrt', '-f', str(rt_priority - 10 * (not loop)), *line]
        return line

    helpers = [subprocess.Popen(command('--serve', role, loop=role in LOOP), env=env)
               for role in SHAPES[shape]]
    try:
        plant = subprocess.run(command('--plant', shape, '--ticks', str(ticks)), env=env,
                               capture_output=True, text=True, timeout=600)
        if plant.returncode:
            raise RuntimeError(f'{shape}: the plant failed:\n{plant.stderr}')
        return float(plant.stdout.split()[-1])
    finally:
        for helper in helpers:
            helper.terminate()
        for helper in helpers:
            helper.wait(timeout=10)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--ticks', type=int, default=3000, help='ticks per run')
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--rt-priority', type=int, default=0, metavar='N',
                        help='SCHED_FIFO priority of the loop (default 0: off)')
    parser.add_argument('--serve', choices=sorted(ROLES), help=argparse.SUPPRESS)
    parser.add_argument('--plant', choices=sorted(SHAPES), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        serve(args.serve)
        return
    if args.plant:
        print(run_plant(args.plant, args.ticks))
        return
    rt = args.rt_priority
    print(f'machine: {describe()}; {datetime.now():%Y-%m-%d %H:%M}; '
          + (f'SCHED_FIFO {rt} / {rt - 10}' if rt else 'default scheduling'))
    for shape in SHAPES:
        rates = [measure(shape, args.ticks, rt) for _ in range(args.repeats)]
        median = statistics.median(rates)
        print(f'{shape}: {args.ticks} ticks, median {median:.0f} ticks/s = '
              f'{median * DT_NS / 1e9:.1f}x real time at 100 Hz '
              f'(runs: {", ".join(f"{r:.0f}" for r in rates)})')


if __name__ == '__main__':
    main()
