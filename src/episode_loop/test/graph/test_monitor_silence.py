"""The monitor names a lost node by its alive messages: a node whose messages stop, after
``alive_timeout``; one never heard from, by the graph's silence (the plant), or by a publisher on
the graph that never writes (any watched node). It never judges silence alone while the plant is
heard from, nor a node that never came, nor anyone after it was itself starved, and it takes a
node's messages from that node only."""

from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest
import rclpy
from episode_loop.episode_monitor_node import UNHEARD_SILENCE, EpisodeMonitorNode
from episode_loop.graph import write_episode_file
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from numpy.random import default_rng
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import odometry_msg
from spacegnc_util.ros.node_main import announce_alive
from spacegnc_util.ros.qos import ALIVE_PERIOD, ALIVE_QOS
from spacegnc_util.ros.spinning import spin_until

SILENCE = 0.5
#: Over the node's ALIVE_PERIOD (1 s), so that a node that writes is never late.
ALIVE_TIMEOUT = 2.0


@pytest.fixture
def plant_alive():
    return False


@pytest.fixture
def silence():
    return SILENCE


@pytest.fixture
def first_input():
    return True


@pytest.fixture
def monitor(tmp_path, plant_alive, silence, first_input):
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=80 + os.getpid() % 20)
    episode = write_episode_file(episode_setup(sample_scenario(default_rng(0))), tmp_path)
    result = tmp_path / 'result.json'
    node = EpisodeMonitorNode(parameter_overrides=[
        Parameter('episode_file', value=str(episode)), Parameter('result_file', value=str(result)),
        Parameter('silence_timeout', value=silence),
        Parameter('alive_timeout', value=ALIVE_TIMEOUT)])
    plant = rclpy.create_node('plant_sim')                  # the states' publisher
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    executor.add_node(plant)
    alive = announce_alive(plant, 'plant_sim') if plant_alive else None
    assert spin_until(executor, lambda: ('plant_sim' in node._beats) == bool(alive))
    if first_input:
        publish_first_input(executor, plant)

    yield node, plant, executor, result
    executor.shutdown()
    node.destroy_node()
    plant.destroy_node()
    rclpy.try_shutdown()


def publish_first_input(executor, plant) -> None:
    base = T.publisher(plant, T.BASE_ODOM)
    assert spin_until(executor, lambda: base.get_subscription_count() >= 1)
    pose = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    base.publish(odometry_msg(0, 'world', 'base', pose, np.zeros(6)))


def cause(result) -> str:
    return json.loads(result.read_text())['cause']


def test_a_silent_plant_never_heard_from_is_lost(monitor):
    _, _, executor, result = monitor
    assert spin_until(executor, result.is_file, timeout=10 * SILENCE)
    assert cause(result) == 'lost_node:plant_sim'


@pytest.mark.parametrize('plant_alive', [True])
def test_a_node_that_writes_is_never_lost_and_one_that_stops_is(monitor):
    """Silence is no verdict while the plant writes every second; once its timer stops (the
    process died, or hangs), the plant is lost after ``alive_timeout``."""
    node, plant, executor, result = monitor
    spin_until(executor, result.is_file, timeout=2 * ALIVE_TIMEOUT)
    assert not result.is_file()
    for timer in plant.timers:
        timer.cancel()
    stopped = time.monotonic()
    assert spin_until(executor, result.is_file, timeout=3 * ALIVE_TIMEOUT)
    assert time.monotonic() - stopped > ALIVE_TIMEOUT - ALIVE_PERIOD
    assert cause(result) == 'lost_node:plant_sim'


@pytest.mark.parametrize('plant_alive', [True])
def test_a_node_on_the_graph_never_heard_from_is_lost(monitor):
    """``ctc_controller`` killed at 0.9 s under load, before its first message reached the
    monitor: its publisher stays on the graph (until the participant lease), nothing comes."""
    node, plant, executor, result = monitor
    plant.create_publisher(T.alive('ctc_controller').type, T.alive('ctc_controller').name,
                           ALIVE_QOS)
    start = time.monotonic()
    assert spin_until(executor, result.is_file, timeout=10 * SILENCE)
    assert time.monotonic() - start > UNHEARD_SILENCE * SILENCE
    assert cause(result) == 'lost_node:ctc_controller'


@pytest.mark.parametrize(('plant_alive', 'silence'), [(True, 2.0)])
def test_a_node_never_heard_from_is_named_before_the_plants_safe_hold_ends_the_silence(
        monitor, silence):
    """The fault matrix: ``nav_noise`` killed at 0.58 s, never heard from; 10 s later the
    plant's safe hold (its ``effort_timeout``) stepped on, the graph was no longer silent, and
    a rule at twice ``silence_timeout`` never fired. Here the plant steps on at 1.9 times
    (``silence`` 2 s: the rule fires at 3 s, within one of the monitor's 0.5 s timer ticks,
    well before 3.8 s)."""
    node, plant, executor, result = monitor
    plant.create_publisher(T.alive('nav_noise').type, T.alive('nav_noise').name, ALIVE_QOS)
    assert spin_until(executor, lambda: 'nav_noise' in node._appeared)
    base = T.publisher(plant, T.BASE_ODOM)
    pose = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    base.publish(odometry_msg(10_000_000, 'world', 'base', pose, np.zeros(6)))   # silence
    resume = time.monotonic() + 1.9 * silence
    spin_until(executor, lambda: result.is_file() or time.monotonic() > resume, timeout=10.0)
    for tick in range(2, 100):                  # the safe hold's states, a tick at a time
        base.publish(odometry_msg(tick * 10_000_000, 'world', 'base', pose, np.zeros(6)))
        spin_until(executor, result.is_file, timeout=0.02)
    assert result.is_file() and cause(result) == 'lost_node:nav_noise'


@pytest.mark.parametrize('plant_alive', [True])
def test_a_watched_node_that_writes_or_never_came_is_not_lost(monitor):
    node, plant, executor, result = monitor
    controller = rclpy.create_node('ctc_controller')
    executor.add_node(controller)
    announce_alive(controller, 'ctc_controller')    # as every node does
    spin_until(executor, result.is_file, timeout=2 * ALIVE_TIMEOUT)
    assert not result.is_file()                   # nor is the recorder, which never came
    assert 'ctc_controller' in node._beats and 'recorder' not in node._beats
    controller.destroy_node()


@pytest.mark.parametrize('plant_alive', [True])
def test_another_nodes_messages_on_an_alive_topic_are_refused_and_counted(monitor):
    """A publisher on ``episode/alive/recorder`` that is not the recorder keeps nothing alive:
    its messages are counted ``untrusted``, the recorder is never heard from."""
    node, plant, executor, result = monitor
    announce_alive(plant, 'recorder')
    refused = T.alive('recorder').name, 'untrusted'
    assert spin_until(executor, lambda: node.rejections.by_topic[refused] >= 2,
                      timeout=3 * ALIVE_PERIOD + 2)
    assert 'recorder' not in node._beats


@pytest.mark.parametrize('plant_alive', [True])
def test_a_starved_monitor_reads_its_queued_messages_before_it_judges(monitor):
    """The monitor (and here the plant, on its executor) stalled for longer than
    ``alive_timeout``: on waking its watch timer fires first, late, and judges nothing until the
    plant's next message is read."""
    node, plant, executor, result = monitor
    time.sleep(ALIVE_TIMEOUT + 0.5)               # nothing spins: the monitor is starved
    spin_until(executor, result.is_file, timeout=ALIVE_TIMEOUT)
    assert not result.is_file()


@pytest.mark.parametrize(('plant_alive', 'first_input'), [(True, False)])
def test_messages_that_stop_before_the_first_input_are_timed_from_it(monitor):
    """A realtime fault trial: a live recorder's messages stalled for over 5 s while the graph
    started up, and it was named lost before tick 0. The time runs from the first input."""
    node, plant, executor, result = monitor
    for timer in plant.timers:                      # the plant's messages stop...
        timer.cancel()
    spin_until(executor, result.is_file, timeout=ALIVE_TIMEOUT + 1.0)
    assert not result.is_file()                     # ...before the episode's first input
    publish_first_input(executor, plant)
    start = time.monotonic()
    assert spin_until(executor, result.is_file, timeout=3 * ALIVE_TIMEOUT)
    assert time.monotonic() - start > ALIVE_TIMEOUT - 0.5
    assert cause(result) == 'lost_node:plant_sim'
