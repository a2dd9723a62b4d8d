"""The fuel-success trade-off of several sets of docking actors:
``python -m monte_carlo.docking_fuel_sweep DIR [DIR ...]``.

Each folder (an exported policy, e.g. one per ``--fuel-l1`` / ``--mean-fuel-l1`` weight; ``mappo``
for the shipped actors) runs three campaigns of :mod:`.docking_report` (Table X links, 0.2 m
position noise, and omega = 0 for Table XII's fuel), the deployed agents (heard-state filter and
shield), and the collision-agnostic LQR runs once as the fuel reference. The default campaign
seed is 1, which none of the reported campaigns (seed 0) uses: the weights are chosen here and
measured there. Writes ``sweep.csv``, ``sweep.md`` (with each folder's weights from its
``policy.yaml``) and ``tradeoff.png`` into ``OUT``.
"""

from __future__ import annotations

import argparse
import csv
from dataclasses import replace
from pathlib import Path

import torch
import yaml
from multi_agent_docking.campaign import shipped_policy
from multi_agent_docking.figures import plot_fuel_tradeoff

from .core.statistics import success_rate
from .docking_report import VARIANTS, fuel_mean, run_variant

SWEPT = ('main', 'noise_0.2', 'fuel_mappo')
COLUMNS = ('label', 'fuel_l1', 'mean_fuel_l1', 'frames', 'success', 'success_low',
           'success_noise_0.2', 'fuel', 'fuel_vs_lqr', 'policy')


def _weights(folder: Path) -> dict:
    """The fuel weights and frames of the run that exported ``folder`` (0 when not set)."""
    meta = yaml.safe_load((folder / 'policy.yaml').read_text())
    train = meta.get('train_config', {})
    return {'fuel_l1': train.get('fuel_l1', 0.0), 'mean_fuel_l1': train.get('mean_fuel_l1', 0.0),
            'frames': meta.get('frames', '')}


def _successes(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r['success'] == 'True']


def sweep(policies: list[str], runs: int, seed: int, out: Path, workers: int = 2
          ) -> list[dict]:
    """One row per policy folder (see :data:`COLUMNS`); percentages in %."""
    variants = {v.name: v for v in VARIANTS}
    lqr_rows, _ = run_variant(variants['fuel_lqr'], runs, seed, out / 'lqr' / 'fuel_lqr',
                              workers)
    lqr_fuel = fuel_mean(_successes(lqr_rows), 'mean')
    table = []
    for policy in policies:
        folder = shipped_policy() if policy == 'mappo' else Path(policy)
        label = 'shipped' if policy == 'mappo' else folder.parent.name
        results = {name: run_variant(replace(variants[name], guidance=str(folder)), runs,
                                     seed, out / label / name, workers)[0]
                   for name in SWEPT}
        main = success_rate(len(_successes(results['main'])), len(results['main']))
        noise = success_rate(len(_successes(results['noise_0.2'])), len(results['noise_0.2']))
        fuel = fuel_mean(_successes(results['fuel_mappo']), 'mean')
        table.append({'label': label, **_weights(folder), 'success': 100 * main.value,
                      'success_low': 100 * main.low, 'success_noise_0.2': 100 * noise.value,
                      'fuel': fuel, 'fuel_vs_lqr': 100 * (fuel / lqr_fuel - 1),
                      'policy': str(folder)})
        print(table[-1], flush=True)
    return table


def write(table: list[dict], runs: int, seed: int, out: Path) -> None:
    with (out / 'sweep.csv').open('w', newline='') as stream:
        writer = csv.DictWriter(stream, COLUMNS)
        writer.writeheader()
        writer.writerows(table)
    lines = [f'{runs} episodes a campaign, campaign seed {seed}; deployed agents (filter, shield)',
             '', '| actors | fuel_l1 (per N s) | mean_fuel_l1 | frames | Table X | Wilson low '
             '| 0.2 m noise | fuel (N s) | fuel vs LQR |', '|---' * 9 + '|']
    lines += [f"| {r['label']} | {r['fuel_l1']:g} | {r['mean_fuel_l1']:g} | {r['frames']} | "
              f"{r['success']:.2f} % | {r['success_low']:.2f} % | {r['success_noise_0.2']:.2f} % "
              f"| {r['fuel']:.4f} | {r['fuel_vs_lqr']:+.1f} % |" for r in table]
    (out / 'sweep.md').write_text('\n'.join(lines) + '\n')
    plot_fuel_tradeoff(table, out / 'tradeoff.png')


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('policies', nargs='+', metavar='DIR',
                        help="policy folders (actor_<i>.pt, policy.yaml); 'mappo': the shipped")
    parser.add_argument('--runs', type=int, default=2000)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--out', default='results/docking_fuel_sweep')
    parser.add_argument('--workers', type=int, default=2, help='local worker processes')
    args = parser.parse_args(argv)
    for policy in args.policies:
        if policy != 'mappo' and not (Path(policy) / 'policy.yaml').is_file():
            parser.error(f'policies: {policy!r} holds no policy.yaml')
    torch.set_num_threads(1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = sweep(args.policies, args.runs, args.seed, out, args.workers)
    write(table, args.runs, args.seed, out)
    print((out / 'sweep.md').read_text())
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
