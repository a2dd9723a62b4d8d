"""The monitor takes the states, which tick 0 waits for, only once it holds the liveliness of
every node it watches: a node killed after tick 0 always lapses and is named (one killed before
the match had no liveliness to lapse, and the episode went unjudged)."""

from __future__ import annotations

import json
import os

import pytest
import rclpy
from episode_loop.episode_monitor_node import EpisodeMonitorNode
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from numpy.random import default_rng
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.node_main import announce_alive
from spacegnc_util.ros.spinning import spin_until


@pytest.fixture
def graph(tmp_path):
    """A monitor watching ``plant_sim``, and a node of that name publishing the states."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=80 + os.getpid() % 20)
    episode = write_episode_file(episode_setup(sample_scenario(default_rng(0))), tmp_path)
    result = tmp_path / 'result.json'
    monitor = EpisodeMonitorNode(parameter_overrides=[
        Parameter('episode_file', value=str(episode)), Parameter('result_file', value=str(result)),
        Parameter('watch_nodes', value=['plant_sim']), Parameter('wait_for_watched', value=True)])
    plant = rclpy.create_node('plant_sim')
    executor = SingleThreadedExecutor()
    executor.add_node(monitor)
    executor.add_node(plant)
    states = T.publisher(plant, T.JOINT_STATES)

    yield plant, states, executor, result
    executor.shutdown()
    monitor.destroy_node()
    plant.destroy_node()
    rclpy.try_shutdown()


def test_the_states_are_taken_once_every_watched_node_is_alive_and_a_lapse_is_named(graph):
    plant, states, executor, result = graph
    # Discovery has matched the plant's other endpoints long before: still no subscriber.
    assert not spin_until(executor, lambda: states.get_subscription_count() > 0, timeout=2.0)
    alive = announce_alive(plant, 'plant_sim')
    assert spin_until(executor, lambda: states.get_subscription_count() > 0)
    plant.destroy_publisher(alive)                  # the liveliness lapses: the node is gone
    assert spin_until(executor, result.is_file)
    assert json.loads(result.read_text())['cause'] == 'lost_node:plant_sim'
