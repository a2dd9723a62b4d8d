"""Deadline on the controller: how the plant knows its efforts have stopped coming.

Realtime mode holds the last effort for at most ``deadline_ticks`` ticks (zero-order hold); past
that the controller counts as lost and the plant goes to a safe hold (arm brakes on, base wrench
zero), as a flight computer would on a missed deadline.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from spacegnc_util.core.validation import require


@dataclass
class EffortWatchdog:
    """Ticks since the last fresh effort, against a deadline."""

    deadline_ticks: int = 3
    _last: int | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        require(self.deadline_ticks >= 1, 'deadline_ticks', 'must be >= 1')

    def fed(self, tick: int) -> None:
        """An effort for ``tick`` arrived."""
        self._last = tick if self._last is None else max(self._last, tick)

    def expired(self, tick: int) -> bool:
        """At ``tick``, no effort for more than ``deadline_ticks`` ticks (counted from tick 0
        when none came yet)."""
        last = 0 if self._last is None else self._last
        return tick - last > self.deadline_ticks
