"""A recorded episode replayed through a fresh episode_monitor reproduces its verdict exactly:
motion synchronisation (paper 000) and post-grasp reconfiguration on the ball joint (paper 001,
whose verdict judges the target's attitude and carries the ee error and the joint angle)."""

import json
import os
import subprocess
import time
from dataclasses import replace

import numpy as np
import pytest
from episode_bags import info, read_messages
from episode_loop.graph import EpisodeGraph, executable
from episode_loop.tasks import post_grasp
from episode_loop.tasks.motion_sync import episode_setup
from episodes import POST_GRASP_NEAR_GOAL, near_goal
from rclpy.serialization import deserialize_message
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import ns_from_stamp


@pytest.mark.parametrize('setup', [
    episode_setup(near_goal(duration=12.0)),
    post_grasp.TASK.setup(replace(POST_GRASP_NEAR_GOAL, payload_kind='spherical',
                                  residual_spin_deg=(0.5, -0.5, 0.5))),
], ids=['motion_sync', 'post_grasp_spherical'])
def test_replaying_the_bag_through_the_monitor_gives_the_recorded_verdict(setup, tmp_path):
    bag = tmp_path / 'bag'
    recorded = EpisodeGraph(setup, tmp_path / 'run', record=bag).run(240.0)
    assert recorded.result is not None, recorded.cause
    summary = info(bag)
    assert summary.complete
    counts = {topic.name: topic.count for topic in summary.topics}
    for topic in (T.CLOCK, T.EE_POSE, T.BASE_ODOM, T.GRASP_POSE, T.SERVICER_MARKERS,
                  T.TARGET_MARKERS, T.STATUS):
        assert counts.get(topic.resolved(), 0) > 0, topic.name
    # Every tick 0..1200 of the true state is in the bag: nothing was dropped.
    stamps = {ns_from_stamp(deserialize_message(data, T.JOINT_STATES.type).header.stamp)
              for _, _, _, data in read_messages(bag, [T.JOINT_STATES.resolved()])}
    assert stamps == {k * 10_000_000 for k in range(1201)}

    # A fresh graph of two processes: the monitor, judging what the replay plays back.
    replayed = tmp_path / 'replayed.json'
    domain = int(os.environ.get('ROS_DOMAIN_ID', '7')) % 90 + 140
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    monitor = subprocess.Popen(
        [str(executable('episode_loop', 'episode_monitor')), '--ros-args',
         '-p', f'episode_file:={tmp_path / "run" / "episode.yaml"}', '-p', 'use_sim_time:=true',
         '-p', f'result_file:={replayed}'], env=env, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL)
    try:
        play = subprocess.run(
            [str(executable('episode_bags', 'replay')), '--ros-args', '-p', f'bag:={bag}',
             '-p', 'rate:=4.0', '-p', 'delay:=2.0',
             '-p', 'use_sim_time:=false'],
            env=env, capture_output=True, text=True, timeout=120)
        assert play.returncode == 0, play.stdout + play.stderr
        deadline = time.monotonic() + 30
        while not replayed.is_file() and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        monitor.send_signal(2)
        monitor.wait(timeout=10)
    again = json.loads(replayed.read_text())
    original = recorded.result
    assert again['success'] == original['success']
    assert again['cause'] == original['cause']
    assert set(again) == set(original)
    series = [key for key, value in original.items() if isinstance(value, list)]
    assert {'t', 'along', 'across', 'attitude'} <= set(series)     # + the task's extra columns
    for key in series:
        np.testing.assert_array_equal(again[key], original[key], err_msg=key)
    np.testing.assert_equal(again['first_entry'], original['first_entry'])   # NaN: never in
    assert again['min_singular_value'] == original['min_singular_value']
