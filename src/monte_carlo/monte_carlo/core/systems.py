"""Campaign systems: what a Monte Carlo campaign runs, behind one small interface.

The campaign runner (``monte_carlo.campaign``) owns everything around the episodes: the scenario
file, per-run seeds, workers (local processes or Ray), the results file, resume, statistics and
the report. A *system* owns its parameters and its episodes, and lives in the package that owns
them: the runner names none. To plug one in, give a module a ``SYSTEM`` object with these
members and declare it in the entry-point group ``spacegnc.systems`` of its package's
``setup.py``, ``'docking = multi_agent_docking.campaign:SYSTEM'`` (imported only when a scenario
file names it)::

    class DockingSystem:
        name = 'docking'
        columns = ('spin_deg', 'final_distance', 'fuel')   # result columns, report order
        parameters = ('spin_deg',)               # those of columns that are drawn inputs
        backends = ('inproc',)                   # 'ros' too if it has a ROS graph
        batch_size = 1000                        # runs per worker task (vectorised plants: many)

        def validate(self, campaign: CampaignSpec) -> None:
            '''Raise ValueError('<field>: <reason>') for a bad fixed value or distribution,
            e.g. 'fixed.chasers: must be >= 1' or 'distributions.spin_deg: ...'.'''

        def run_batch(self, runs: Sequence[RunSpec]) -> Iterable[dict]:
            '''One row per run, any order: {'run': spec.index, 'success': bool, 'cause': str
            ('' on success), <any of columns>: float | int | str, 'series': optional dict of
            equal-length 1-D arrays with a 't' key (s), kept for the envelope figure}.'''

The report plots success against every sampled distribution and every column named in
``parameters``. A run's randomness comes from its seed alone, through ``spec.rng(stream)``
(stream 0 drew ``spec.sampled``; systems use 1 and up), so a run re-run alone
(``spacegnc mc SCENARIO --only RUN``) or in another batch is the same run. ``spec.sampled``
holds the values drawn from the file's ``distributions`` (dotted names -> values),
``spec.campaign.fixed`` the fixed ones and ``spec.parameters()`` both merged; a system may draw
more itself (motion_sync draws paper 000's randomisation from stream 1). A run that raises
becomes a failed row with cause ``error`` and its traceback; the runner retries a failed batch
one run at a time so that only the bad run is lost. The runner adds ``seed``, the sampled
values and ``wall_s``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import cache
from importlib.metadata import EntryPoint, entry_points
from typing import Protocol

from .scenario_file import CampaignSpec, RunSpec

#: Entry-point group of the systems: ``name = module:SYSTEM``.
GROUP = 'spacegnc.systems'


class System(Protocol):
    """What a campaign runs (see the module docstring)."""

    name: str
    columns: tuple[str, ...]
    parameters: tuple[str, ...]
    backends: tuple[str, ...]
    batch_size: int

    def validate(self, campaign: CampaignSpec) -> None: ...

    def run_batch(self, runs: Sequence[RunSpec]) -> Iterable[dict]: ...


@cache
def installed() -> dict[str, EntryPoint]:
    """The installed systems by name, nothing imported (read once: a worker asks per batch)."""
    return {entry.name: entry for entry in entry_points(group=GROUP)}


def get_system(name: str) -> System:
    """The registered system ``name``; a ValueError naming ``system`` if it is unknown or its
    package is not installed."""
    systems = installed()
    if name not in systems:
        raise ValueError(f'system: unknown system {name!r} (one of {", ".join(sorted(systems))})')
    entry = systems[name]
    try:
        return entry.load()
    except ModuleNotFoundError as exc:
        raise ValueError(f'system: {name!r} needs the {entry.module.split(".")[0]} package, '
                         f'which is not installed ({exc}); run tools/bootstrap') from None
