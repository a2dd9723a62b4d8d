"""What every task's scenario shares: the loop's rates and their checks.

Every task runs on the same loop (:mod:`episode_loop.core.loop`), so every scenario carries the
same timing fields (``duration``, ``controller_rate_hz``, ``monitor_rate_hz``,
``guidance_period``, ``min_singular_value``) under the same rules: the monitor period a whole
number of control ticks, the guidance period a whole number of monitor periods, the episode a
whole number of guidance periods (the graph stops at the duration, the in-process episode at a
guidance step: they are one episode only when these coincide).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from spacegnc_util.core.validation import require, require_positive

from ..core.pose_errors import Thresholds


def check_vector(field_name: str, value: object, size: int) -> None:
    """A ValueError naming ``field_name`` unless ``value`` is ``size`` finite numbers."""
    values = np.asarray(value, dtype=float).reshape(-1)
    require(values.size == size and bool(np.all(np.isfinite(values))), field_name,
            f'expected {size} finite numbers, got {value!r}')


def check_whole(field_name: str, ratio: float, message: str) -> None:
    """A ValueError naming ``field_name`` unless ``ratio`` is a whole number >= 1."""
    require(abs(ratio - round(ratio)) < 1e-9 and round(ratio) >= 1, field_name, message)


@dataclass(frozen=True)
class EpisodeTiming:
    """Base of every task's scenario dataclass: the loop's rates (the module docstring) and the
    success region, with the papers' values; a task's own fields follow these."""

    duration: float = 420.0
    controller_rate_hz: float = 100.0
    monitor_rate_hz: float = 10.0
    guidance_period: float = 0.3
    min_singular_value: float = 0.02
    thresholds: Thresholds = field(default_factory=Thresholds)

    def check_timing(self) -> None:
        """The timing rules of the module docstring, each failure naming its field."""
        for name in ('duration', 'controller_rate_hz', 'monitor_rate_hz', 'guidance_period'):
            require_positive(name, getattr(self, name))
        require(self.min_singular_value >= 0.0, 'min_singular_value', 'must be >= 0')
        check_whole('monitor_rate_hz', self.controller_rate_hz / self.monitor_rate_hz,
                    'must divide controller_rate_hz')
        check_whole('guidance_period', self.guidance_period * self.monitor_rate_hz,
                    'must be a whole number of monitor periods')
        check_whole('duration', self.duration / self.guidance_period,
                    f'must be a whole number of guidance periods ({self.guidance_period} s)')

    @property
    def dt(self) -> float:
        return 1.0 / self.controller_rate_hz

    @property
    def monitor_dt(self) -> float:
        return 1.0 / self.monitor_rate_hz

    @property
    def ticks_per_sample(self) -> int:
        return int(round(self.controller_rate_hz / self.monitor_rate_hz))

    @property
    def samples_per_step(self) -> int:
        return int(round(self.guidance_period * self.monitor_rate_hz))


@dataclass(frozen=True)
class FunctionTask:
    """A :class:`~episode_loop.core.task.Task` made of its module's functions (one object per
    task, no class of its own to repeat the same three forwarding methods)."""

    name: str
    scenario_type: type
    randomisation_type: type
    sample_fn: Callable[..., Any]
    setup_fn: Callable[[Any], Any]
    errors_fn: Callable[..., Any]

    def sample(self, rng: np.random.Generator, randomisation: Any = None,
               base: Any = None) -> Any:
        return self.sample_fn(rng, randomisation, base)

    def setup(self, scenario: Any) -> Any:
        return self.setup_fn(scenario)

    def errors(self, base_rotation: Any, ee: Any, goal: Any, **payload: Any) -> Any:
        return self.errors_fn(base_rotation, ee, goal, **payload)
