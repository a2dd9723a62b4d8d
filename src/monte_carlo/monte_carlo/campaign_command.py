"""``spacegnc mc`` and ``spacegnc report``: Monte Carlo campaigns and their reports.

``mc`` exits 0 when every run it was asked for has a row, 1 when a run raised (its traceback is
in the results and the report; a run whose workers kept dying counts so), 2 on bad input, 130
when interrupted (finished runs are kept: ``--resume`` continues). A worker that dies costs its
run alone: the run is redone on a new worker and the campaign goes on. Its last line is the
verdict with the Wilson interval. The runner and the report (the systems' dynamics, matplotlib)
are imported when a handler runs.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

import yaml


def _mc(args: argparse.Namespace) -> int:
    from spacegnc_util.core.native_stderr import native_stderr_held

    from .campaign import Options, check_options, load_campaign, run_campaign
    from .core.results import read_rows

    values = dict(assignment(text) for text in args.set)
    if args.duration is not None:
        values['duration'] = args.duration
    with native_stderr_held():      # urdfdom's lines on a bad servicer.urdf: into the error's
        campaign = load_campaign(args.scenario, seed=args.seed, guidance=args.guidance,
                                 values=values)
    runs = campaign.runs if args.runs is None else args.runs
    if args.only is None and runs < 1:
        raise ValueError(f'runs: need at least one run, got {runs}')
    runs = max(runs, 1)             # --only redoes one run, whatever the file's count
    cores = os.cpu_count() or 1
    workers = args.workers if args.workers is not None else (
        cores if args.backend == 'inproc' else max(1, cores // 2))
    options = Options(runs=runs, backend=args.backend, workers=workers, ray=args.ray,
                      record=args.record, resume=args.resume, only=args.only)
    check_options(campaign, options)       # bad input: exit 2 before anything is written
    name = campaign.name if args.only is None else f'{campaign.name}_run{args.only}'
    out = Path(args.out or Path('results/mc') / name)
    print(f'campaign {campaign.name}: {campaign.system}, {campaign.guidance} guidance, '
          f'seed {campaign.seed}, ' + (f'run {args.only} alone' if args.only is not None
                                       else f'{runs} runs')
          + f', {args.backend} backend on ' + (f'Ray ({args.ray})' if args.ray
                                               else f'{workers} worker(s)') + f' -> {out}')
    try:
        rate = run_campaign(campaign, out, options)
    except KeyboardInterrupt:
        print(f'interrupted: finished runs are in {out}/results.csv; continue with --resume')
        return 130
    except RuntimeError as exc:
        print(f'spacegnc: error: {exc}')
        return 1
    errors = sum(row['cause'] == 'error' for row in read_rows(out / 'results.csv'))
    if errors:
        print(f'{errors} run(s) raised: tracebacks in {out / "report.md"}')
    print(f'results: {out / "results.csv"}')
    print(f'report: {out / "report.md"}')
    print(rate)
    return 1 if errors else 0


def assignment(text: str) -> tuple[str, Any]:
    """``--set a.b=VALUE`` -> ``('a.b', VALUE as YAML)``."""
    name, sep, value = text.partition('=')
    if not sep or not name:
        raise ValueError(f'set: expected NAME=VALUE (YAML), got {text!r}')
    try:
        return name, yaml.safe_load(value)
    except yaml.YAMLError as exc:
        raise ValueError(f'set: {name}: not a YAML value: {exc}') from None


def _report(args: argparse.Namespace) -> int:
    from .report import write_report

    path = write_report(Path(args.results))
    print(f'report: {path}')
    return 0


def register_mc(commands: argparse._SubParsersAction) -> None:
    """Add ``mc`` to the ``spacegnc`` subcommands."""
    mc = commands.add_parser('mc', help='a Monte Carlo campaign: results table, success rate '
                             'with its Wilson interval, report with figures')
    mc.add_argument('scenario', help='a shipped scenario (motion_sync, motion_sync_omega_err, '
                    '...) or a scenario YAML file')
    mc.add_argument('--runs', type=int, help="number of runs (default: the file's runs)")
    mc.add_argument('--seed', type=int, help="campaign seed (default: the file's seed)")
    mc.add_argument('--backend', choices=('inproc', 'ros'), default='inproc',
                    help='inproc: the cores in worker processes (fast); ros: each run the ROS '
                    'graph of separate node processes on its own ROS_DOMAIN_ID')
    mc.add_argument('--workers', type=int,
                    help='local worker processes (default: all cores; ros: one per two cores)')
    mc.add_argument('--ray', metavar='auto|ADDRESS',
                    help='run on a Ray cluster instead of local workers')
    mc.add_argument('--record', type=int, nargs='?', const=-1, default=0, metavar='N',
                    help='record the first N runs to MCAP, runs/run_<i>/bag (ros backend; '
                    'no N: every run)')
    mc.add_argument('--out', help='campaign folder (default results/mc/<scenario>)')
    mc.add_argument('--resume', action='store_true',
                    help='continue the campaign in --out: run only the runs without a row')
    mc.add_argument('--only', type=int, metavar='RUN',
                    help='redo run RUN alone, same seed (default out: '
                    'results/mc/<scenario>_run<RUN>)')
    mc.add_argument('--duration', type=float, help='episode length, s (sets fixed.duration)')
    mc.add_argument('--set', action='append', default=[], metavar='NAME=VALUE',
                    help="fix a parameter (dotted, YAML value), e.g. --set 'locks=[{joint: 3}]'"
                    '; replaces its distribution')
    mc.add_argument('--guidance', help="classical, classical_aware (told the joints' "
                    "health), ppo or a policy file (default: the file's)")
    mc.set_defaults(handler=_mc)


def register_report(commands: argparse._SubParsersAction) -> None:
    """Add ``report`` to the ``spacegnc`` subcommands."""
    report = commands.add_parser('report', help="rebuild a campaign's report.md and figures")
    report.add_argument('results', help='the campaign folder (spacegnc mc --out)')
    report.set_defaults(handler=_report)
