"""Recorder overhead: messages dropped (goal 0) and the CPU the recorder spends per message.

Publishes ``--count`` messages on each of the episode's three state topics (JointState of 7
joints, Odometry, Clock) at ``--rate`` Hz through the installed ``recorder`` process (reliable,
volatile: the strictest case, nothing kept for a late subscriber), stops it with SIGINT and
reads the bag back. CPU is the recorder process's user + system time (``wait4``) minus that of
an idle recorder alive for as long (start-up, discovery), divided by the messages recorded.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/recorder_overhead.py
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import rclpy
from episode_bags import info
from episode_loop.graph import executable
from machine import describe
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from spacegnc_util.ros import topics as T

TOPICS = (T.JOINT_STATES, T.BASE_ODOM, T.CLOCK)


def start_recorder(bag: Path, env: dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen([str(executable('episode_bags', 'recorder')), '--ros-args',
                             '-p', f'output:={bag}'], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def stop(recorder: subprocess.Popen) -> float:
    """SIGINT the recorder; its CPU seconds (user + system) over its whole life."""
    recorder.send_signal(signal.SIGINT)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        pid, _, usage = os.wait4(recorder.pid, os.WNOHANG)
        if pid:
            recorder.returncode = 0
            return usage.ru_utime + usage.ru_stime
        time.sleep(0.02)
    recorder.kill()
    raise RuntimeError('the recorder did not stop within 30 s of SIGINT')


def publish(count: int, rate: float) -> float:
    """Publish ``count`` messages per topic at ``rate`` Hz once matched; the wall seconds."""
    node = rclpy.create_node('benchmark_publisher')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    publishers = [node.create_publisher(topic.type, topic.name, qos) for topic in TOPICS]
    deadline = time.monotonic() + 60
    while not all(p.get_subscription_count() for p in publishers):
        if time.monotonic() > deadline:
            raise RuntimeError('the recorder did not subscribe within 60 s')
        time.sleep(0.02)
    time.sleep(0.5)                # both sides of every match settled
    joints = JointState(name=[f'joint{i}' for i in range(1, 8)], position=[0.1] * 7,
                        velocity=[0.2] * 7, effort=[0.3] * 7)
    start = time.monotonic()
    for i in range(count):
        joints.position[0] = float(i)
        for publisher, msg in zip(publishers, (joints, Odometry(), Clock()), strict=True):
            publisher.publish(msg)
        time.sleep(max(0.0, start + (i + 1) / rate - time.monotonic()))
    wall = time.monotonic() - start
    for publisher in publishers:
        publisher.wait_for_all_acked(Duration(seconds=5))
    node.destroy_node()
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--count', type=int, default=2000, help='messages per topic')
    parser.add_argument('--rate', type=float, default=200.0, help='Hz per topic')
    args = parser.parse_args()
    domain = int(os.environ.get('ROS_DOMAIN_ID') or 215 + os.getpid() % 18)
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    os.environ.update(env)
    print(f'machine: {describe()}')
    print(f'{args.count} messages x {len(TOPICS)} topics at {args.rate:g} Hz, '
          f'ROS_DOMAIN_ID {domain}')
    with tempfile.TemporaryDirectory() as tmp:
        rclpy.init(domain_id=domain)
        try:
            recorder = start_recorder(Path(tmp) / 'bag', env)
            began = time.monotonic()
            wall = publish(args.count, args.rate)
            time.sleep(0.5)
            lifetime = time.monotonic() - began
            busy = stop(recorder)
        finally:
            rclpy.try_shutdown()
        summary = info(Path(tmp) / 'bag')
        size = sum(f.stat().st_size for f in summary.files)
        # The same recorder, idle (another domain, no traffic) for as long.
        idle_env = {**env, 'ROS_DOMAIN_ID': str(215 + (domain - 214) % 18)}
        idle = start_recorder(Path(tmp) / 'idle', idle_env)
        time.sleep(lifetime)
        baseline = stop(idle)
    recorded = summary.message_count
    published = args.count * len(TOPICS)
    print(f'published {published} in {wall:.2f} s, recorded {recorded}, '
          f'dropped {published - recorded}')
    per_message = (busy - baseline) / max(recorded, 1)
    print(f'recorder CPU: {busy:.2f} s loaded, {baseline:.2f} s idle over {lifetime:.1f} s; '
          f'overhead {per_message * 1e6:.0f} us/message, '
          f'{100 * (busy - baseline) / wall:.0f}% of one core while publishing')
    print(f'bag: {summary.duration_ns / 1e9:.2f} s, {size / 2**20:.2f} MiB, '
          f'{"complete" if summary.complete else "INCOMPLETE"}')


if __name__ == '__main__':
    main()
