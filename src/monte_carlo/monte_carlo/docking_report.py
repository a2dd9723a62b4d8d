"""Paper 004's Monte Carlo evaluation, all of it: ``python -m monte_carlo.docking_report``.

Runs each campaign through the Monte Carlo runner (the same results store and report as
``spacegnc mc docking``; the equivalent command is printed beside each), then writes
``summary.md`` with the table of results, ``min_distance.png`` (Fig. 2) and
``trajectories.png`` (Fig. 3) into ``OUT`` (default ``results/docking``).

The MAPPO rows are the deployed agents (actors, heard-state filter and collision shield)
unless they say "alone". Fuel (Table XII) is measured at omega = 0: the MAPPO agents over their
successful episodes, the LQR collision-agnostic (collisions recorded, not ending the episode)
over its docked ones.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import torch
from multi_agent_docking.campaign import controller
from multi_agent_docking.core.comm import CommConfig
from multi_agent_docking.core.config import N_AGENTS, TaskConfig
from multi_agent_docking.core.eval_sim import simulate
from multi_agent_docking.core.evaluation import draw_episodes
from multi_agent_docking.figures import plot_min_distance, plot_trajectories

from .campaign import Options, load_campaign, run_campaign
from .core.results import read_rows
from .core.statistics import success_rate


@dataclass(frozen=True)
class Variant:
    name: str
    what: str
    guidance: str = 'mappo'
    values: tuple[tuple[str, object], ...] = ()

    def command(self, runs: int, seed: int, out: Path) -> str:
        sets = ''.join(f" --set '{k}={_yaml(v)}'" for k, v in self.values)
        guidance = '' if self.guidance == 'mappo' else f' --guidance {self.guidance}'
        return (f'spacegnc mc docking --runs {runs} --seed {seed}{guidance}{sets} '
                f'--out {out}/docking_{self.name}')


def _yaml(value: object) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)


VARIANTS = (
    Variant('main', 'MAPPO, Table X links'),
    Variant('paper_agents', 'MAPPO alone (no heard-state filter, no shield: as the paper), '
            'Table X links', values=(('heard_filter', False), ('shield', False))),
    Variant('perfect', 'MAPPO, perfect links', values=(('comm', 'perfect'),)),
    Variant('slow', 'MAPPO, initial velocities in [-0.001, 0.001]',
            values=(('task.speed_range', 0.001),)),
    Variant('noise_0.1', 'MAPPO, position noise 0.1 m', values=(('comm.position_sigma', 0.1),)),
    Variant('noise_0.2', 'MAPPO, position noise 0.2 m', values=(('comm.position_sigma', 0.2),)),
    Variant('noise_0.2_paper_agents', 'MAPPO alone, position noise 0.2 m',
            values=(('comm.position_sigma', 0.2), ('heard_filter', False), ('shield', False))),
    Variant('lqr', 'LQR, Table X links', 'lqr'),
    Variant('fuel_mappo', 'MAPPO, omega = 0 (fuel)', values=(('spin_deg', 0.0),)),
    Variant('fuel_lqr', 'LQR, omega = 0, collision-agnostic (fuel)', 'lqr',
            values=(('spin_deg', 0.0), ('stop_on_collision', False))),
)


def run_variant(variant: Variant, runs: int, seed: int, out: Path, workers: int = 2
                ) -> tuple[list[dict], float]:
    campaign = load_campaign('docking', seed=seed, guidance=variant.guidance,
                             values=dict(variant.values))
    start = time.perf_counter()
    run_campaign(campaign, out, Options(runs=runs, workers=workers, progress=False))
    return read_rows(out / 'results.csv'), time.perf_counter() - start


def fuel_mean(rows: list[dict], agent: int | str) -> float:
    """Mean of ``fuel_<agent>`` (an index or 'mean') over ``rows``, N s (nan for none)."""
    key = f'fuel_{agent}'
    return float(np.mean([float(r[key]) for r in rows])) if rows else math.nan


def summarise(results: dict[str, tuple[list[dict], float]], variants: Sequence[Variant],
              runs: int, seed: int, out: Path) -> str:
    lines = ['| campaign | success | 95 % Wilson | failures | wall (s) | command |',
             '|---|---|---|---|---|---|']
    for variant in variants:
        rows, wall = results[variant.name]
        ok = sum(r['success'] == 'True' for r in rows)
        rate = success_rate(ok, len(rows))
        causes: dict[str, int] = {}
        for r in rows:
            if r['cause']:
                causes[r['cause']] = causes.get(r['cause'], 0) + 1
        failures = ', '.join(f'{k} {v}' for k, v in sorted(causes.items())) or 'none'
        collided = sum(r['inter_collision'] == 'True' for r in rows)
        lines.append(f'| {variant.what} | {ok}/{len(rows)} = {100 * rate.value:.2f} % | '
                     f'{100 * rate.low:.2f}–{100 * rate.high:.2f} % | {failures} '
                     f'(close passes < 0.15 m: {collided}) | {wall:.0f} | '
                     f'`{variant.command(runs, seed, out)}` |')
    main_rows = results['main'][0]
    distances = np.array([float(r['min_distance']) for r in main_rows])
    plot_min_distance(distances, out / 'min_distance.png')
    lines += ['', f'Minimum inter-agent distance (main): mean {distances.mean():.3f} m, '
              f'{100 * np.mean(distances < 0.2):.2f} % of episodes below 0.2 m '
              '(paper: 0.303 m, 3.32 %).', '',
              '| fuel (N s), omega = 0 | ' + ' | '.join(f'chaser {i + 1}' for i in range(N_AGENTS))
              + ' | mean |', '|---' * (N_AGENTS + 2) + '|']
    rl = [r for r in results['fuel_mappo'][0] if r['success'] == 'True']
    lqr = [r for r in results['fuel_lqr'][0] if r['success'] == 'True']
    for label, rows in (('MAPPO (successful episodes)', rl), ('LQR (docked, collisions '
                                                             'ignored)', lqr)):
        lines.append(f'| {label}, n = {len(rows)} | ' + ' | '.join(
            f'{fuel_mean(rows, i):.3f}' for i in range(N_AGENTS))
            + f' | {fuel_mean(rows, "mean"):.3f} |')
    lines.append('| relative change | ' + ' | '.join(
        f'{100 * (fuel_mean(rl, i) / fuel_mean(lqr, i) - 1):+.1f} %' for i in range(N_AGENTS))
        + f' | {100 * (fuel_mean(rl, "mean") / fuel_mean(lqr, "mean") - 1):+.1f} % |')
    return '\n'.join(lines) + '\n'


def trajectories(out: Path, guidance: str = 'mappo', episodes: int = 20,
                 spin_deg: float = 0.057) -> Path:
    """Fig. 3: ``episodes`` random initial conditions at a constant spin, Table X links."""
    task = replace(TaskConfig(), spin_deg=spin_deg, spin_range_deg=0.0)
    init, noise = draw_episodes([np.random.default_rng(10**6 + i) for i in range(episodes)],
                                task)
    outcome = simulate(controller(guidance, task), init, noise, task, CommConfig(), record=True)
    ok = int(outcome.success.sum())
    return plot_trajectories(outcome.trajectory.numpy(), out / 'trajectories.png',
                             f'{episodes} episodes at {spin_deg} deg/s: {ok} docked')


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', type=int, default=10_000)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--out', default='results/docking')
    parser.add_argument('--policy', default='mappo', metavar='DIR',
                        help='actors of the MAPPO rows (default: the shipped ones)')
    parser.add_argument('--workers', type=int, default=2, help='local worker processes')
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    out = Path(args.out)
    variants = [replace(v, guidance=args.policy) if v.guidance == 'mappo' else v
                for v in VARIANTS]
    results = {}
    for variant in variants:
        print(f'{variant.what}: {variant.command(args.runs, args.seed, out)}', flush=True)
        results[variant.name] = run_variant(variant, args.runs, args.seed,
                                            out / f'docking_{variant.name}', args.workers)
    text = summarise(results, variants, args.runs, args.seed, out)
    trajectories(out, args.policy)
    (out / 'summary.md').write_text(text)
    print(text)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
