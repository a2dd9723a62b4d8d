"""plant_sim in process: lockstep stepping, bad efforts rejected, counted, never integrated;
efforts past the actuator limits saturated; only the controller's efforts and the monitor's
status taken."""

from functools import partial

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from space_manipulator_dynamics.core.plant import PlantConfig, PlantSetup
from space_manipulator_dynamics.plant_sim_node import PlantSimNode
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import (
    joint_state_arrays,
    joint_state_msg,
    ns_from_stamp,
    wrench_msg,
)
from spacegnc_util.ros.joint_health import failed_joints
from spacegnc_util.ros.spinning import spin_until

NAMES = tuple(f'joint{i}' for i in range(1, 8))
DT_NS = 10_000_000
#: The base actuators' limits (the controller section's, as the episode file has them).
BASE_FORCE, BASE_TORQUE = 100.0, 50.0


DOMAIN = 110


@pytest.fixture
def graph(ros, episode_file, params):
    episode = episode_file(controller={'config': {'max_base_force': BASE_FORCE,
                                                  'max_base_torque': BASE_TORQUE}})
    node = rclpy.create_node('ctc_controller')             # the publisher the plant trusts
    received = {'states': [], 'status': [], 'health': []}
    T.subscription(node, T.JOINT_STATES, received['states'].append)
    T.subscription(node, T.JOINT_HEALTH, received['health'].append)
    T.subscription(node, T.STATUS, received['status'].append)
    effort = T.publisher(node, T.JOINT_EFFORT)
    wrench = T.publisher(node, T.BASE_WRENCH)
    overrides = {'episode_file': episode, 'start_delay': 0.0, **params}
    plant = PlantSimNode(parameter_overrides=[Parameter(k, value=v)
                                              for k, v in overrides.items()])
    executor = SingleThreadedExecutor()
    executor.add_node(plant)
    executor.add_node(node)

    yield plant, effort, wrench, received, partial(spin_until, executor)
    executor.shutdown()
    plant.destroy_node()
    node.destroy_node()


def counted(received, key):
    counts = [int(v.value) for m in received['status'] for s in m.status for v in s.values
              if s.name == 'plant_sim' and v.key == key]
    return max(counts, default=0)


def rejected(received, kind):
    return counted(received, f'rejected.{kind}')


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
    # Braked, but no joint failed: the health a failure-aware guidance reads stays clear.
    assert spin_until(lambda: len(received['health']) > 20)
    assert failed_joints(received['health'][-1], NAMES, T.JOINT_HEALTH.name) == ()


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


def test_efforts_past_the_actuator_limits_are_saturated_and_the_plant_lives(graph):
    """Issue defect 1: one effort and one wrench of 1e30 for the current tick made the step
    diverge (ValueError, plant_sim lost). They are clipped to the actuator limits."""
    plant, effort, wrench, received, spin_until = graph
    assert spin_until(lambda: len(received['states']) == 1)
    effort.publish(joint_state_msg(0, NAMES, [], [], np.full(7, 1e30)))
    wrench.publish(wrench_msg(0, 'base', [1e30, -1e30, 1e30, 1e30, 1e30, -1e30]))
    assert spin_until(lambda: len(received['states']) == 2)
    for kind in ('joint_torque', 'base_force', 'base_torque'):
        assert spin_until(lambda kind=kind: counted(received, f'saturated.{kind}') == 1), kind
    # The step taken is the one at the limits, bit for bit.
    reference = PlantSetup(PlantConfig()).build()
    reference.step(reference.servicer.effort_limits,
                   [BASE_FORCE, -BASE_FORCE, BASE_FORCE, BASE_TORQUE, BASE_TORQUE, -BASE_TORQUE])
    q1, v1 = joint_state_arrays(received['states'][1], NAMES)
    layout = reference.servicer.layout
    np.testing.assert_array_equal(q1, reference.q[layout.arm_q])
    np.testing.assert_array_equal(v1, reference.v[layout.arm_v])
    # Within the limits nothing is clipped: the next tick's efforts go in as sent.
    effort.publish(joint_state_msg(DT_NS, NAMES, [], [], np.full(7, 0.5)))
    wrench.publish(wrench_msg(DT_NS, 'base', np.zeros(6)))
    assert spin_until(lambda: len(received['states']) == 3)
    reference.step(np.full(7, 0.5), np.zeros(6))
    np.testing.assert_array_equal(joint_state_arrays(received['states'][2], NAMES)[0],
                                  reference.q[layout.arm_q])
    assert counted(received, 'saturated.joint_torque') == 1


def test_a_step_the_integrator_refuses_is_counted_and_the_tick_runs_without_effort(graph):
    """Whatever the core's step raises (ValueError: diverged, state kept), the node lives:
    the efforts are rejected (kind 'diverged') and the tick runs with the actuators off."""
    plant, effort, wrench, received, spin_until = graph
    assert spin_until(lambda: len(received['states']) == 1)
    core_step = plant._plant.step
    calls = []

    def diverging_once(joint, base_wrench):
        calls.append(np.array(joint))
        if len(calls) == 1:
            raise ValueError('plant.state: integration diverged at t = 0.000 s; state kept')
        core_step(joint, base_wrench)

    plant._plant.step = diverging_once
    effort.publish(joint_state_msg(0, NAMES, [], [], np.full(7, 0.5)))
    wrench.publish(wrench_msg(0, 'base', np.zeros(6)))
    assert spin_until(lambda: len(received['states']) == 2)
    assert spin_until(lambda: rejected(received, 'diverged') == 1)
    np.testing.assert_array_equal(calls[1], 0.0)                 # the retry: no effort
    reference = PlantSetup(PlantConfig()).build()
    reference.step(np.zeros(7), np.zeros(6))
    np.testing.assert_array_equal(joint_state_arrays(received['states'][1], NAMES)[1],
                                  reference.v[reference.servicer.layout.arm_v])
    assert not plant._hold


def status_msg(name, message, values=()):
    status = DiagnosticStatus(name=name, message=message,
                              values=[KeyValue(key=k, value=v) for k, v in values])
    return DiagnosticArray(status=[status])


def test_only_the_monitor_ends_the_episode_and_only_the_controller_steps_the_plant(graph):
    """Issue defects 3 and 4: a status named episode_monitor with a verdict, from any other
    node, stopped the plant; efforts from any node stepped it. Both are rejected, counted
    ('untrusted'); the real monitor's verdict still stops it, and says so."""
    plant, effort, wrench, received, spin_until = graph
    intruder = rclpy.create_node('intruder')
    monitor = rclpy.create_node('episode_monitor')
    executor = plant.executor
    executor.add_node(intruder)
    executor.add_node(monitor)
    try:
        assert spin_until(lambda: len(received['states']) == 1)
        fake_status = T.publisher(intruder, T.STATUS)
        fake_effort = T.publisher(intruder, T.JOINT_EFFORT)
        fake_wrench = T.publisher(intruder, T.BASE_WRENCH)
        fake_status.publish(status_msg('episode_monitor', 'verdict: success', [('t', '3.0')]))
        assert spin_until(lambda: rejected(received, 'untrusted') == 1)
        fake_status.publish(status_msg('intruder', 'hello'))     # not the monitor's: ignored
        fake_effort.publish(joint_state_msg(0, NAMES, [], [], np.full(7, 0.5)))
        fake_wrench.publish(wrench_msg(0, 'base', np.zeros(6)))
        assert spin_until(lambda: rejected(received, 'untrusted') == 3)
        assert not plant._verdict_seen and plant._tick == 0 and plant._joint_tick == -1
        # The controller's efforts step it.
        effort.publish(joint_state_msg(0, NAMES, [], [], np.full(7, 0.5)))
        wrench.publish(wrench_msg(0, 'base', np.zeros(6)))
        assert spin_until(lambda: len(received['states']) == 2)
        # The monitor's verdict stops it.
        T.publisher(monitor, T.STATUS).publish(status_msg('episode_monitor',
                                                          'verdict: success'))
        assert spin_until(lambda: plant._verdict_seen)
        effort.publish(joint_state_msg(DT_NS, NAMES, [], [], np.full(7, 0.5)))
        wrench.publish(wrench_msg(DT_NS, 'base', np.zeros(6)))
        spin_until(lambda: False, timeout=0.3)
        assert len(received['states']) == 2
        assert rejected(received, 'untrusted') == 3
    finally:
        executor.remove_node(intruder)
        executor.remove_node(monitor)
        intruder.destroy_node()
        monitor.destroy_node()
