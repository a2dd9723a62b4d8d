"""The lockstep join of a node's inputs by stamp (plain Python: no message, no rclpy).

A lockstep node acts on tick k once every input it needs for k is in: the inputs come on
separate topics, in any order, and a later tick's may come before an earlier tick's are
complete. :class:`StampJoin` keeps each input's value under its stamp until the node takes a
complete tick:

- :meth:`add` keeps a value and hands back its tick's values once all of them are in (the
  node acts on whichever tick completes);
- :meth:`put` then :meth:`take` for a node that goes through its ticks in its own order, or
  needs only some of the inputs at some ticks (the controller takes the set-point at guidance
  ticks only, the monitor the end-effector pose at sample ticks only);
- :meth:`drop_before` forgets the ticks older than the one served, when they can no longer be.

A second value of one input at one stamp replaces the first. What a node accepts (a stamp
older than the tick it waits for, a sub-step it does not act on, one too far ahead) is the
node's to decide before it puts. At most ``limit`` stamps are kept (``limit`` is the history a
topic of the graph keeps, ``EPISODE_QOS``'s depth), so no input can grow the memory. Past it:

- a stamp older than the last one taken goes first, the oldest of them (an input that never
  completed its tick: a tick that far behind has lost its messages anyway);
- else the stamp farthest ahead goes, the new one if it is that far: a flood of stamps in the
  future never pushes out the tick the node is about to serve.

:meth:`put` says how many values went, for the node to count.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable

#: Stamps a join keeps at the most by default (``EPISODE_QOS``'s history depth).
LIMIT = 1000


class StampJoin:
    """Values of the inputs ``names`` (any hashable: a string, a chaser index), by stamp."""

    def __init__(self, names: Iterable[Hashable], limit: int = LIMIT) -> None:
        self.names = tuple(names)
        if not self.names or len(set(self.names)) != len(self.names):
            raise ValueError(f'names: expected distinct input names, got {self.names}')
        if limit < 1:
            raise ValueError(f'limit: must be at least 1, got {limit}')
        self._known = frozenset(self.names)
        self._limit = limit
        self._pending: dict[int, dict[Hashable, object]] = {}
        self._taken = None                     # the last stamp taken
        #: Values that went past the limit, in all.
        self.dropped = 0

    def put(self, name: Hashable, ns: int, value: object) -> int:
        """Keep ``value`` of input ``name`` stamped ``ns`` (replacing one kept before); how
        many values went to keep the limit (0 but past it; 1 if it was this one)."""
        if name not in self._known:
            raise KeyError(f'{name!r} is not an input of this join ({self.names})')
        values = self._pending.get(ns)
        dropped = 0
        if values is None:
            if len(self._pending) >= self._limit:
                oldest, farthest = min(self._pending), max(self._pending)
                if self._taken is not None and oldest < self._taken:
                    dropped = len(self._pending.pop(oldest))
                elif ns > farthest:
                    self.dropped += 1
                    return 1
                else:
                    dropped = len(self._pending.pop(farthest))
            values = self._pending[ns] = {}
        values[name] = value
        self.dropped += dropped
        return dropped

    def take(self, ns: int, names: Iterable[Hashable] | None = None) -> tuple | None:
        """The values of ``names`` (all inputs by default) at ``ns``, in that order, removed
        from the join; ``None``, and nothing removed, while one of them is missing."""
        names = self.names if names is None else tuple(names)
        values = self._pending.get(ns)
        if values is None or any(name not in values for name in names):
            return None
        taken = tuple(values.pop(name) for name in names)
        self._taken = ns if self._taken is None else max(self._taken, ns)
        if not values:
            del self._pending[ns]
        return taken

    def add(self, name: Hashable, ns: int, value: object) -> tuple | None:
        """:meth:`put`, then every input's value at ``ns`` (in the order of :attr:`names`) if
        that completed the tick, else ``None``."""
        self.put(name, ns, value)
        return self.take(ns)

    def drop_before(self, ns: int) -> None:
        """Forget every stamp older than ``ns``."""
        for old in [k for k in self._pending if k < ns]:
            del self._pending[old]

    def __len__(self) -> int:
        """How many stamps have values waiting."""
        return len(self._pending)

    def stamps(self) -> list[int]:
        """The stamps with values waiting, oldest first."""
        return sorted(self._pending)
