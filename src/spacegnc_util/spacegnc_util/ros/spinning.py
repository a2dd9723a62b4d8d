"""Spin an executor until something has happened: how in-process node tests wait for DDS."""

from __future__ import annotations

import time
from collections.abc import Callable

from rclpy.executors import Executor


def spin_until(executor: Executor, condition: Callable[[], bool], timeout: float = 10.0,
               step: float = 0.05) -> bool:
    """Spin until ``condition()`` holds or ``timeout`` wall seconds pass; its last value."""
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=step)
    return condition()
