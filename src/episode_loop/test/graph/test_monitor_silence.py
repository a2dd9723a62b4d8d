"""The monitor names a node it never saw alive (killed before its liveliness was held): the
plant by its silence, any watched node by a liveliness publisher on the graph that is never
asserted. It never judges silence alone while the plant's liveliness is held (that one lapses by
itself, naming the plant), nor a node that never came."""

from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest
import rclpy
from episode_loop.episode_monitor_node import EpisodeMonitorNode
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from numpy.random import default_rng
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import odometry_msg
from spacegnc_util.ros.node_main import announce_alive
from spacegnc_util.ros.qos import ALIVE_QOS
from spacegnc_util.ros.spinning import spin_until

SILENCE = 0.5
#: Under the 3.3 s in which DDS asserts an automatic liveliness by itself.
UNASSERTED = 1.0


@pytest.fixture
def plant_alive():
    return False


@pytest.fixture
def monitor(tmp_path, plant_alive):
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=80 + os.getpid() % 20)
    episode = write_episode_file(episode_setup(sample_scenario(default_rng(0))), tmp_path)
    result = tmp_path / 'result.json'
    node = EpisodeMonitorNode(parameter_overrides=[
        Parameter('episode_file', value=str(episode)), Parameter('result_file', value=str(result)),
        Parameter('silence_timeout', value=SILENCE),
        Parameter('liveliness_timeout', value=UNASSERTED)])
    plant = rclpy.create_node('plant_sim')                  # the states' publisher
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(plant)
    alive = announce_alive(plant, 'plant_sim') if plant_alive else None
    assert spin_until(executor, lambda: ('plant_sim' in node._held) == bool(alive))
    base = T.publisher(plant, T.BASE_ODOM)
    assert spin_until(executor, lambda: base.get_subscription_count() >= 1)
    pose = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    base.publish(odometry_msg(0, 'world', 'base', pose, np.zeros(6)))    # the first input

    yield node, (plant, alive), executor, result
    executor.shutdown()
    node.destroy_node()
    plant.destroy_node()
    rclpy.try_shutdown()


def test_a_silent_plant_never_seen_alive_is_lost(monitor):
    _, _, executor, result = monitor
    assert spin_until(executor, result.is_file, timeout=10 * SILENCE)
    assert json.loads(result.read_text())['cause'] == 'lost_node:plant_sim'


@pytest.mark.parametrize('plant_alive', [True])
def test_silence_is_no_verdict_while_the_plant_is_alive_and_its_lapse_is(monitor):
    node, (plant, alive), executor, result = monitor
    start = time.monotonic()
    spin_until(executor, result.is_file, timeout=4 * SILENCE)
    assert not result.is_file() and time.monotonic() - start > 3 * SILENCE
    plant.destroy_publisher(alive)                  # the liveliness lapses: the node is gone
    assert spin_until(executor, result.is_file)
    assert json.loads(result.read_text())['cause'] == 'lost_node:plant_sim'


@pytest.mark.parametrize('plant_alive', [True])
def test_a_node_whose_liveliness_publisher_is_never_asserted_is_lost(monitor):
    """``ctc_controller`` killed at 0.9 s under load, before it asserted its liveliness: its
    publisher stays on the graph (until the participant lease), its liveliness never comes."""
    node, (plant, _), executor, result = monitor
    plant.create_publisher(T.alive('ctc_controller').type, T.alive('ctc_controller').name,
                           ALIVE_QOS)          # never written: DDS would assert it at 3.3 s
    start = time.monotonic()
    assert spin_until(executor, result.is_file, timeout=3.0)
    assert time.monotonic() - start > UNASSERTED
    assert json.loads(result.read_text())['cause'] == 'lost_node:ctc_controller'


@pytest.mark.parametrize('plant_alive', [True])
def test_a_watched_node_that_asserts_its_liveliness_or_never_came_is_not_lost(monitor):
    node, (plant, _), executor, result = monitor
    announce_alive(plant, 'ctc_controller')        # as every node does when a watcher matches
    spin_until(executor, result.is_file, timeout=3 * UNASSERTED)
    assert not result.is_file()                   # nor is the recorder, which never came
    assert 'ctc_controller' in node._held and 'recorder' not in node._held
