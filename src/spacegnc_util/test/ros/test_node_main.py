"""A node stopped by SIGINT ends cleanly wherever the interrupt lands: inside rclpy's C++
deserialiser it comes out as pybind11's TypeError caused by the KeyboardInterrupt (the fault
matrix: the launcher's SIGINT left a traceback in guidance's log); any other error still
raises."""

import os

import pytest
from spacegnc_util.ros.node_main import run


def node_raising(error: BaseException):
    """A factory of a node whose first timer callback raises ``error``."""
    def factory():
        import rclpy

        node = rclpy.create_node('interrupted')

        def fire() -> None:
            raise error
        node.create_timer(0.01, fire)
        return node
    return factory


def interrupt_in_deserialiser() -> TypeError:
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as interrupt:
            raise TypeError('Unable to convert function return value to a Python type!') \
                from interrupt
    except TypeError as error:
        return error


@pytest.fixture(autouse=True)
def domain(monkeypatch):
    monkeypatch.setenv('ROS_DOMAIN_ID', str(40 + os.getpid() % 20))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


def test_an_interrupt_inside_the_deserialiser_ends_the_node_cleanly():
    run(node_raising(interrupt_in_deserialiser()), 'interrupted', [])


def test_a_type_error_of_the_node_itself_still_raises():
    with pytest.raises(TypeError, match='a real bug'):
        run(node_raising(TypeError('a real bug')), 'interrupted', [])
