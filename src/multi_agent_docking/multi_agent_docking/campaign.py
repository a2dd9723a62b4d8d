"""The ``docking`` campaign system (``spacegnc mc docking``): paper 004's Monte Carlo.

A scenario file's ``fixed`` section (and ``--set``) may hold ``task`` (any
:class:`~.core.config.TaskConfig` field, e.g. ``task.speed_range``), ``comm`` (any
:class:`~.core.comm.CommConfig` field; ``comm: perfect`` for none), ``spin_deg`` (one target
spin for every run, deg/s; default Table IV's range), ``stop_on_collision`` (false: the
paper's collision-agnostic LQR fuel reference), ``heard_filter`` (false: the agents observe
what they hear unfiltered, as the paper's did; :mod:`.core.heard_filter`) and ``shield``
(false: the actors' commands go out without the collision shield, as the paper's did;
:mod:`.core.shield`; the LQR baseline has neither). ``guidance`` is
``mappo`` (the shipped actors), ``lqr``, or a folder holding ``actor_0.pt`` .. ``actor_2.pt``.

Each run draws its episode (Table IV, then its communication and observation noise) from the
run's generator 1 alone, so a run is the same alone (``--only``) or in any batch; a batch is
simulated vectorised, grouped by its resolved configuration. ``--backend ros`` runs each
episode as the ROS graph instead (:mod:`.graph`), the same episode, with ``--record`` bags.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from pathlib import Path
from typing import Any

from spacegnc_util.core.dataclass_io import from_dict
from spacegnc_util.core.validation import require

from .core.comm import PERFECT, CommConfig
from .core.config import N_AGENTS, TaskConfig
from .core.eval_sim import Controller

FLAGS = ('stop_on_collision', 'heard_filter', 'shield')
PARAMETER_KEYS = ('task', 'comm', 'spin_deg', *FLAGS)
GUIDANCES = ('mappo', 'lqr')


def shipped_policy() -> Path:
    """The folder of the trained actors shipped with the package."""
    return Path(str(files('multi_agent_docking') / 'policies'))


@dataclass(frozen=True)
class RunConfig:
    """One run's resolved configuration (hashable: runs sharing it are simulated together)."""

    task: TaskConfig
    comm: CommConfig
    stop_on_collision: bool
    heard_filter: bool
    shield: bool


def run_config(parameters: Mapping[str, Any]) -> RunConfig:
    """:class:`RunConfig` from a run's parameters; ValueError naming the field."""
    unknown = sorted(set(parameters) - set(PARAMETER_KEYS))
    require(not unknown, f'fixed.{unknown[0]}' if unknown else '',
            f'unknown parameter (expected one of {", ".join(PARAMETER_KEYS)})')
    task_values = dict(parameters.get('task') or {})
    if parameters.get('spin_deg') is not None:
        task_values.update(spin_deg=parameters['spin_deg'], spin_range_deg=0.0)
    task = from_dict(TaskConfig, task_values, 'task')
    comm_values = parameters.get('comm') or {}
    comm = PERFECT if comm_values == 'perfect' else from_dict(CommConfig, comm_values, 'comm')
    flags = {name: parameters.get(name, True) for name in FLAGS}
    for name, value in flags.items():
        require(isinstance(value, bool), name, f'expected true or false, got {value!r}')
    return RunConfig(task, comm, **flags)


@cache
def controller(guidance: str, task: TaskConfig, shield: bool = True) -> Controller:
    """The campaign's guidance, loaded once per worker process (the actors under the
    collision shield unless ``shield`` is false)."""
    from .core.lqr import LqrController
    from .core.policy import PolicyController
    from .core.shield import Shield
    if guidance == 'lqr':
        return LqrController(task)
    folder = shipped_policy() if guidance == 'mappo' else Path(guidance)
    if guidance != 'mappo' and not folder.is_dir():
        raise ValueError(f'guidance: {guidance!r} is neither {" nor ".join(GUIDANCES)} nor a '
                         'folder of actor_<i>.pt files')
    return PolicyController.from_files([folder / f'actor_{i}.pt' for i in range(N_AGENTS)],
                                       Shield() if shield else None)


class DockingSystem:
    """Paper 004: three chasers, the evaluation simulator with Table X's links."""

    name = 'docking'
    parameters = ('spin_deg',)
    columns = ('min_distance', 'inter_collision', 'dock_time', 'fuel_0', 'fuel_1', 'fuel_2',
               'fuel_mean')
    backends = ('inproc', 'ros')
    batch_size = 1000

    def validate(self, campaign) -> None:
        """Resolve the fixed values and every distribution's extremes; load the guidance."""
        config = run_config(dict(campaign.fixed))
        for name, distribution in campaign.distributions.items():
            for value in distribution.extremes():
                try:
                    run_config(campaign.parameters({name: value}))
                except ValueError as exc:
                    raise ValueError(f'distributions.{name} = {value!r}: {exc}') from None
        controller(campaign.guidance if campaign.guidance != 'classical' else 'mappo',
                   config.task, config.shield)

    def run_batch(self, runs: Sequence) -> Iterable[dict]:
        import torch

        from .core.evaluation import run_episodes
        torch.set_num_threads(1)
        if runs and runs[0].backend == 'ros':
            yield from (self._run_graph(spec) for spec in runs)
            return
        groups: dict[RunConfig, list] = {}
        for spec in runs:
            groups.setdefault(run_config(spec.parameters()), []).append(spec)
        for config, specs in groups.items():
            guidance = specs[0].campaign.guidance
            policy = controller(guidance if guidance != 'classical' else 'mappo', config.task,
                                config.shield)
            rows = run_episodes(policy, [spec.rng(1) for spec in specs], config.task,
                                config.comm, batch=self.batch_size,
                                stop_on_collision=config.stop_on_collision,
                                heard_filter=config.heard_filter)
            for spec, row in zip(specs, rows, strict=True):
                yield _row(spec.index, row)

    def _run_graph(self, spec) -> dict:
        """One run as the ROS graph, on the run's domain, in its folder."""
        from .core.episode import DockingEpisode, DockingEpisodeFile
        from .graph import DockingGraph
        config = run_config(spec.parameters())
        guidance = spec.campaign.guidance
        episode = DockingEpisode(spec.seed, (1,), guidance if guidance != 'classical'
                                 else 'mappo', config.task, config.comm,
                                 config.stop_on_collision, config.heard_filter, config.shield)
        run_dir = Path(spec.run_dir)
        graph = DockingGraph(DockingEpisodeFile(episode), run_dir, domain_id=spec.domain_id,
                             record=run_dir / 'bag' if spec.record else None)
        outcome = graph.run(timeout=600.0)
        if outcome.result is None:
            raise RuntimeError(f'docking graph of run {spec.index}: {outcome.cause}')
        row = dict(outcome.result)
        for key in ('seed', 'rejected'):
            row.pop(key)
        return _row(spec.index, row)


def _row(index: int, row: dict) -> dict:
    fuel = [row[f'fuel_{i}'] for i in range(N_AGENTS)]
    return {'run': index, **row, 'fuel_mean': sum(fuel) / N_AGENTS}


SYSTEM = DockingSystem()
