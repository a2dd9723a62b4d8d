"""The capture campaigns' results table (paper 003, issue 15) and minimum-distance histogram.

Reads the ``results.csv`` of each campaign folder named ``<scenario>__<guidance>`` (as
``results/mc/capture/run_all.sh`` writes them) and prints one markdown row per campaign: runs,
reachable runs, capture rate against the reachable runs (Wilson 95 %), collision rate over all
runs (Wilson 95 %: its upper bound is what "0 collisions" guarantees), median time to capture,
the smallest clearance, mean joint-rate use and the filter's interventions; and writes one PNG
of the minimum-distance histograms of every campaign.

    python -m monte_carlo.capture_table results/mc/capture --figure min_distance.png
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from .core.statistics import success_rate


def _true(value: str) -> bool:
    return value == 'True'


def summarise(folder: Path) -> dict:
    """One campaign folder's figures (see the module docstring)."""
    rows = list(csv.DictReader((folder / 'results.csv').open()))
    reachable = [r for r in rows if _true(r['reachable'])]
    captured = [r for r in reachable if _true(r['success'])]
    collided = [r for r in rows if _true(r['collided'])]
    times = [float(r['capture_time']) for r in rows if _true(r['captured'])]
    return {
        'name': folder.name, 'runs': len(rows), 'reachable': len(reachable),
        'capture': success_rate(len(captured), len(reachable)),
        'collision': success_rate(len(collided), len(rows)),
        'time': float(np.median(times)) if times else float('nan'),
        'min_distance': np.array([float(r['min_distance']) for r in rows]),
        'rate_use': float(np.mean([float(r['rate_use']) for r in rows])),
        'changed': sum(int(r['filter_changed']) for r in rows),
        'infeasible': sum(int(r['filter_infeasible']) for r in rows),
        'steps': sum(int(r['steps']) for r in rows),
    }


def row(s: dict) -> str:
    case, _, guidance = s['name'].removeprefix('capture_').partition('__')
    cap, col = s['capture'], s['collision']
    filtered = (f'{s["changed"]}/{s["steps"]} ({s["infeasible"]} slack)'
                if guidance.endswith('+filter') else '-')
    return (f'| {case} | {guidance} | {s["runs"]} | {s["reachable"]} | '
            f'{cap.successes}/{cap.n} = {100 * cap.value:.1f} % '
            f'[{100 * cap.low:.1f}, {100 * cap.high:.1f}] | '
            f'{col.successes}/{col.n} = {100 * col.value:.1f} % (<= {100 * col.high:.1f} %) | '
            f'{s["time"]:.1f} | {1000 * s["min_distance"].min():.0f} | {s["rate_use"]:.2f} | '
            f'{filtered} |')


HEADER = ('| case | guidance | runs | reachable | capture / reachable [95 % Wilson] | '
          'collision (95 % upper) | median capture time s | min clearance mm | rate use | '
          'filter changed / steps |\n|---|---|---|---|---|---|---|---|---|---|')


def figure(summaries: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    cols = min(4, len(summaries))
    rows = -(-len(summaries) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 2.6 * rows), squeeze=False)
    for ax, s in zip(axes.flat, summaries, strict=False):
        ax.hist(1000 * s['min_distance'], bins=40, color='tab:blue')
        ax.axvline(0.0, color='tab:red', lw=1)
        ax.set_title(s['name'].removeprefix('capture_').replace('__', '\n'), fontsize=8)
        ax.set_xlabel('min signed distance over the episode [mm]', fontsize=7)
    for ax in list(axes.flat)[len(summaries):]:
        ax.axis('off')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('folder', type=Path)
    parser.add_argument('--figure', type=Path)
    args = parser.parse_args(argv)
    summaries = [summarise(f) for f in sorted(args.folder.glob('capture_*__*'))
                 if (f / 'results.csv').is_file()]
    summaries = [s for s in summaries if s['runs']]      # a campaign still at its first batch
    print(HEADER)
    for s in summaries:
        print(row(s))
    campaigns = [s for s in summaries if s['runs'] > 1]    # a histogram of one run says nothing
    if args.figure and campaigns:
        figure(campaigns, args.figure)
        print(f'\nfigure: {args.figure}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
