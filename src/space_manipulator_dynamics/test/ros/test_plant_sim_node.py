"""plant_sim in process: lockstep stepping, and bad efforts rejected, counted, never integrated."""

import os
from functools import partial

import numpy as np
import pytest
import rclpy
import yaml
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from space_manipulator_dynamics.core.plant import PlantConfig, PlantSetup
from space_manipulator_dynamics.plant_sim_node import PlantSimNode
from spacegnc_util.core.dataclass_io import to_dict
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    joint_state_arrays,
    joint_state_msg,
    ns_from_stamp,
    wrench_msg,
)
from spacegnc_util.ros.spinning import spin_until

NAMES = tuple(f'joint{i}' for i in range(1, 8))
DT_NS = 10_000_000


@pytest.fixture
def params():
    return {}


@pytest.fixture
def graph(tmp_path, params):
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    rclpy.init(domain_id=110 + os.getpid() % 50)
    episode = tmp_path / 'episode.yaml'
    episode.write_text(yaml.safe_dump({'plant': to_dict(PlantSetup(PlantConfig()))}))
    node = rclpy.create_node('fake_controller')
    received = {'states': [], 'status': []}
    T.subscription(node, T.JOINT_STATES, received['states'].append)
    T.subscription(node, T.STATUS, received['status'].append)
    effort = T.publisher(node, T.JOINT_EFFORT)
    wrench = T.publisher(node, T.BASE_WRENCH)
    overrides = {'episode_file': str(episode), 'start_delay': 0.0, **params}
    plant = PlantSimNode(parameter_overrides=[Parameter(k, value=v)
                                              for k, v in overrides.items()])
    executor = SingleThreadedExecutor()
    executor.add_node(plant)
    executor.add_node(node)

    yield plant, effort, wrench, received, partial(spin_until, executor)
    executor.shutdown()
    plant.destroy_node()
    node.destroy_node()
    rclpy.try_shutdown()


def rejected(received, kind):
    counts = [int(v.value) for m in received['status'] for s in m.status for v in s.values
              if s.name == 'plant_sim' and v.key == f'rejected.{kind}']
    return max(counts, default=0)


def test_plant_steps_once_per_complete_tick_and_rejects_bad_efforts(graph):
    plant, effort, wrench, received, spin_until = graph
    assert spin_until(lambda: len(received['states']) == 1)          # tick 0 is out
    q0 = received['states'][0].position

    def send(joint, ns=0, names=NAMES):
        effort.publish(joint_state_msg(ns, names, [], [], joint))

    bad = np.zeros(7)
    bad[3] = np.nan
    send(bad)
    assert spin_until(lambda: rejected(received, 'nan') == 1)
    send(np.zeros(6))
    assert spin_until(lambda: rejected(received, 'size') == 1)
    send(np.zeros(7), names=NAMES[:-1] + ('elbow',))
    assert spin_until(lambda: rejected(received, 'names') == 1)
    send(np.zeros(7), ns=5 * DT_NS)                                   # not this tick
    assert spin_until(lambda: rejected(received, 'stamp') == 1)
    wrench.publish(wrench_msg(0, 'base', [np.inf, 0, 0, 0, 0, 0]))
    assert spin_until(lambda: rejected(received, 'nan') == 2)
    # Nothing bad was integrated: still at tick 0.
    assert len(received['states']) == 1 and plant._tick == 0
    # A good tick steps the plant exactly once.
    send(np.full(7, 0.5))
    wrench.publish(wrench_msg(0, 'base', np.zeros(6)))
    assert spin_until(lambda: len(received['states']) == 2)
    tick1 = received['states'][1]
    assert ns_from_stamp(tick1.header.stamp) == DT_NS
    q1, v1 = joint_state_arrays(tick1, NAMES)
    assert np.abs(v1).max() > 1e-3 and np.allclose(q1, q0, atol=1e-3)   # it moved, a little
    assert np.all(np.isfinite(q1))


def safe_hold_announced(received):
    return any('safe hold' in s.message for m in received['status'] for s in m.status)


@pytest.mark.parametrize('params', [{'effort_timeout': 0.3}])
def test_lockstep_plant_holds_safe_when_the_controller_goes_silent(graph):
    plant, effort, wrench, received, spin_until = graph
    assert spin_until(lambda: len(received['states']) == 1)
    effort.publish(joint_state_msg(0, NAMES, [], [], np.full(7, 0.5)))
    wrench.publish(wrench_msg(0, 'base', np.zeros(6)))
    assert spin_until(lambda: len(received['states']) == 2)
    # The controller says nothing more: after 0.3 s the plant brakes and keeps ticking.
    assert spin_until(lambda: safe_hold_announced(received), timeout=5.0)
    assert spin_until(lambda: len(received['states']) > 20)
    q_a, v_a = joint_state_arrays(received['states'][-10], NAMES)
    q_b, v_b = joint_state_arrays(received['states'][-1], NAMES)
    np.testing.assert_array_equal(v_b, 0.0)
    np.testing.assert_array_equal(q_a, q_b)


@pytest.mark.parametrize('params', [{'mode': 'realtime', 'deadline_ticks': 3}])
def test_realtime_plant_detects_a_silent_controller_within_three_ticks(graph):
    plant, effort, wrench, received, spin_until = graph
    assert spin_until(lambda: len(received['states']) == 1)
    for k in range(5):                        # answer the first five ticks, then stop
        assert spin_until(lambda k=k: plant._tick >= k)
        stamp = k * DT_NS
        effort.publish(joint_state_msg(stamp, NAMES, [], [], np.full(7, 0.2)))
        wrench.publish(wrench_msg(stamp, 'base', np.zeros(6)))
        assert spin_until(lambda k=k: plant._joint_tick == k)
    last = plant._joint_tick
    assert spin_until(lambda: safe_hold_announced(received), timeout=5.0)
    assert plant._hold
    # The hold began on the first tick past the deadline: within 3 ticks of the silence.
    message = next(s.message for m in received['status'] for s in m.status
                   if 'safe hold' in s.message)
    held_at = float(message.split('t = ')[1].split(' s')[0])
    assert 0.0 < held_at - last * DT_NS / 1e9 <= 0.04 + 1e-9
    assert spin_until(lambda: len(received['states']) > 30)
    np.testing.assert_array_equal(joint_state_arrays(received['states'][-1], NAMES)[1], 0.0)
