"""ROS parameters declared with a default, a description and a range, read in one step."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node


@dataclass(frozen=True)
class Param:
    """One node parameter: ``name`` (dots allowed), ``default``, ``description`` and limits."""

    name: str
    default: Any
    description: str
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] = ()


def _descriptor(param: Param) -> ParameterDescriptor:
    text = param.description
    if param.choices:
        text += f' (one of: {", ".join(param.choices)})'
    descriptor = ParameterDescriptor(description=text)
    if param.minimum is not None or param.maximum is not None:
        low = param.minimum if param.minimum is not None else -1e300
        high = param.maximum if param.maximum is not None else 1e300
        if isinstance(param.default, bool):
            pass
        elif isinstance(param.default, int):
            descriptor.integer_range = [IntegerRange(from_value=int(max(low, -2**62)),
                                                     to_value=int(min(high, 2**62)), step=0)]
        else:
            descriptor.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                                  to_value=float(high), step=0.0)]
    return descriptor


def declare(node: Node, params: Sequence[Param]) -> dict[str, Any]:
    """Declare every parameter and return their values by name.

    :raises ValueError: naming the parameter, for a choice outside ``choices`` (ROS checks the
        numeric ranges itself when a value is set).
    """
    values = {}
    for param in params:
        value = node.declare_parameter(param.name, param.default, _descriptor(param)).value
        if param.choices and value not in param.choices:
            raise ValueError(f'{param.name}: must be one of {", ".join(param.choices)}, '
                             f'got {value!r}')
        values[param.name] = value
    return values
