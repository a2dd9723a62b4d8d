"""A Monte Carlo campaign, headless: scenario file -> runs on workers -> results -> report.

``out/`` holds ``campaign.json`` (the scenario, its digest, the columns), ``results.csv`` (one
row per finished run, see :mod:`.core.results`), ``series/`` (each run's errors at 1 Hz),
``runs/run_<i>/`` (ros backend and ``--only``: the run's resolved scenario, and for ros its
episode file, node logs and ``bag/`` when recorded) and, at the end,
``summary.json``, ``report.md`` and the figures. A resumed campaign must be the same campaign
(same digest); it runs only the runs that have no row.

Everything a campaign is given (the scenario file, its values at every distribution's extremes,
the guidance, ``runs``, ``seed``, ``record``, ``workers``, ``only``) is checked before anything
is written: bad input is one ``ValueError`` naming the field, and ``out`` stays as it was. The
runs are drawn one at a time as workers take them, so memory does not grow with ``runs``.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from spacegnc_util.core.dataclass_io import read_yaml
from tqdm import tqdm

from .core.results import ResultsStore
from .core.scenario_file import (
    MAX_RUNS,
    CampaignSpec,
    RunSpec,
    check_count,
    draw,
    merge,
    parse_campaign,
    run_seed,
    run_spec,
)
from .core.statistics import Rate, success_rate
from .core.systems import get_system
from .report import write_report
from .workers import run_local, run_ray

CAMPAIGN_FILE = 'campaign.json'
COMMON_COLUMNS = ('success', 'cause', 'wall_s', 'traceback')


def max_workers() -> int:
    """The most local worker processes a campaign may start: 8 per core (runs are CPU-bound;
    more only multiply the memory of one imported system per process)."""
    return 8 * (os.cpu_count() or 1)


def scenario_dir() -> Path:
    """``share/monte_carlo/scenarios`` of the sourced workspace."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        path = Path(prefix) / 'share' / 'monte_carlo' / 'scenarios'
        if prefix and path.is_dir():
            return path
    raise ValueError('scenario: the shipped scenarios are not installed (AMENT_PREFIX_PATH; '
                     'run tools/bootstrap)')


def shipped_scenarios() -> list[str]:
    return sorted(path.stem for path in scenario_dir().glob('*.yaml'))


def load_campaign(name_or_path: str, seed: int | None = None, guidance: str | None = None,
                  values: dict[str, Any] | None = None) -> CampaignSpec:
    """A shipped scenario by name (``motion_sync``) or a scenario file, validated, with the
    command line's overrides: ``values`` (dotted name -> value) are fixed, replacing any
    distribution of the same name."""
    path = Path(name_or_path)
    if path.suffix not in ('.yaml', '.yml'):
        path = scenario_dir() / f'{name_or_path}.yaml'
        if not path.is_file():
            raise ValueError(f'scenario: no shipped scenario {name_or_path!r} (one of '
                             f'{", ".join(shipped_scenarios())}; or a .yaml file)')
    campaign = parse_campaign(read_yaml(path, 'scenario'), path.stem)
    if seed is not None:
        check_count('seed', seed, 0)
    changes = {'seed': seed, 'guidance': guidance}
    campaign = replace(campaign, **{k: v for k, v in changes.items() if v is not None})
    if values:
        campaign = replace(campaign, fixed=merge(campaign.fixed, values), distributions={
            k: v for k, v in campaign.distributions.items() if k not in values})
    get_system(campaign.system).validate(campaign)
    return campaign


@dataclass(frozen=True)
class Options:
    """How to run a campaign (the ``spacegnc mc`` options).

    :param runs: run indices 0..runs-1.  :param only: just this run (to redo one alone).
    :param backend: ``inproc`` or ``ros``.  :param workers: local processes.
    :param ray: Ray address (``auto``) instead of local workers.
    :param record: record the first ``record`` runs (ros backend; -1: all).
    :param report: write the report at the end (benchmarks time the runs alone).
    """

    runs: int
    backend: str = 'inproc'
    workers: int = 1
    ray: str | None = None
    record: int = 0
    resume: bool = False
    only: int | None = None
    progress: bool = True
    report: bool = True


def check_options(campaign: CampaignSpec, options: Options) -> None:
    """A ValueError naming the first bad option (nothing is written before this passes)."""
    system = get_system(campaign.system)
    if options.backend not in system.backends:
        raise ValueError(f'backend: {campaign.system} runs on {", ".join(system.backends)}, '
                         f'not {options.backend!r}')
    check_count('runs', options.runs, 1, MAX_RUNS)
    if options.only is not None:
        check_count('only', options.only, 0, MAX_RUNS - 1)
    check_count('workers', options.workers, 1, max_workers())
    check_count('record', options.record, -1)
    if options.record and options.backend != 'ros':
        raise ValueError('record: only the ros backend records bags')
    check_count('seed', campaign.seed, 0)


def run_campaign(campaign: CampaignSpec, out: Path, options: Options) -> Rate:
    """Run what is not done yet, append each row as it finishes, write the report."""
    check_options(campaign, options)
    system = get_system(campaign.system)
    out = Path(out)
    columns = _columns(campaign, system.columns)
    _check_same_campaign(out, campaign, options.resume)
    run_spec(campaign, options.only or 0)        # the seed and the draw work before any write
    store = ResultsStore(out, columns, options.resume)
    _write_json(out / CAMPAIGN_FILE, {
        'scenario': campaign.name, 'digest': campaign.digest(), 'system': campaign.system,
        'guidance': campaign.guidance, 'seed': campaign.seed, 'runs': options.runs,
        'backend': options.backend, 'columns': columns,
        'parameters': sorted({*campaign.distributions, *system.parameters}),
        'file': {'description': campaign.description, 'fixed': campaign.fixed,
                 'randomisation': campaign.randomisation,
                 'distributions': {k: {'dist': type(v).__name__.lower(), **vars(v)}
                                   for k, v in campaign.distributions.items()}}})
    wanted = [options.only] if options.only is not None else range(options.runs)
    done = store.done()
    todo = [i for i in wanted if i not in done]
    size = system.batch_size
    batches = _batches(campaign, out, options, todo, size)
    try:
        if options.ray:
            results = run_ray(campaign.system, batches, options.ray)
        else:
            workers = max(1, min(options.workers, -(-len(todo) // size)))
            results = run_local(campaign.system, batches, workers)
        _run(store, campaign, len(todo), results, options.progress)
    finally:
        store.close()
    if options.report:
        write_report(out)
    successes = sum(row['success'] == 'True' for row in store.rows)
    return success_rate(successes, len(store.rows))


def _batches(campaign: CampaignSpec, out: Path, options: Options, todo: list[int],
             size: int) -> Iterator[list[RunSpec]]:
    """The runs of ``todo`` in batches of ``size``, each drawn when a worker is about to take
    it. A ros run's graph picks a free ROS domain when it starts (``domain_id`` None)."""
    for start in range(0, len(todo), size):
        yield [run_spec(campaign, i, backend=options.backend,
                        run_dir=str(out / 'runs' / f'run_{i:05d}')
                        if options.backend == 'ros' or options.only is not None else '',
                        record=options.record < 0 or i < options.record, domain_id=None)
               for i in todo[start:start + size]]


def _run(store: ResultsStore, campaign: CampaignSpec, total: int,
         results: Iterable[list[dict]], progress: bool) -> None:
    """Append each finished batch's rows; the bar shows runs done, success so far and ETA."""
    successes = sum(row['success'] == 'True' for row in store.rows)
    done = store.done()
    bar = tqdm(total=total, unit='run', file=sys.stderr, disable=not progress,
               dynamic_ncols=True, desc='campaign')
    with bar:
        for batch in results:
            for row in batch:
                if int(row['run']) in done:      # never a second row for one run
                    continue
                done.add(int(row['run']))
                seed = run_seed(campaign.seed, int(row['run']))
                store.append({**row, 'seed': seed, **draw(campaign, seed)})
                successes += bool(row['success'])
            bar.set_postfix_str(f'success {successes}/{len(store.rows)}', refresh=False)
            bar.update(len(batch))


def _columns(campaign: CampaignSpec, system_columns: tuple[str, ...]) -> list[str]:
    names = ['run', 'seed', *sorted(campaign.distributions), *system_columns, *COMMON_COLUMNS]
    return list(dict.fromkeys(names))


def _check_same_campaign(out: Path, campaign: CampaignSpec, resume: bool) -> None:
    path = out / CAMPAIGN_FILE
    if resume and path.is_file():
        try:
            digest = json.loads(path.read_text())['digest']
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ValueError(f'resume: {path} is not a campaign file ({exc!r})') from None
        if digest != campaign.digest():
            raise ValueError(f'resume: {out} holds another campaign (digest {digest}, this one '
                             f'{campaign.digest()}): same scenario file and --seed, or another '
                             '--out')


def _write_json(path: Path, data: dict) -> None:
    partial = path.with_suffix('.partial')
    partial.write_text(json.dumps(data, indent=2, default=list) + '\n')
    os.replace(partial, path)
