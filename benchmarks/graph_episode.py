"""Speed of the episode graph: lockstep real-time factor, realtime latency and deadline misses.

Runs the six node processes of one episode (like ``spacegnc launch``) and prints, with the
machine: lockstep, median over ``--repeats`` episodes of simulated / wall seconds (start-up
excluded: timed from the plant's first tick to the verdict), without and with the recorder (its
overhead on the episode's wall time; messages dropped: true-state ticks missing from the bag);
realtime at 100 Hz, the plant's state-to-effort latency p50 / p99 (tick published -> effort for
it received) and deadline misses. ``--rt-priority N`` runs the nodes under SCHED_FIFO (the
control loop at N, the others at N - 10; :mod:`episode_loop.graph`).

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/graph_episode.py
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import tempfile
from dataclasses import replace
from datetime import datetime
from pathlib import Path

import numpy as np
from episode_bags import info
from episode_loop.graph import EpisodeGraph
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from machine import describe
from spacegnc_util.ros import topics as T

STAMP = re.compile(r'\[(\d+\.\d+)\] \[plant_sim\]: (lockstep|realtime) start')


def lockstep(duration: float, run_dir: Path, record: bool = False,
             rt_priority: int = 0) -> tuple[float, int]:
    """Simulated seconds per wall second, from the first tick to the verdict; and (recording)
    how many ticks of ``servicer/joint_states`` the bag lacks."""
    setup = episode_setup(replace(sample_scenario(np.random.default_rng(0)), duration=duration))
    bag = run_dir / 'bag' if record else None
    outcome = EpisodeGraph(setup, run_dir, record=bag, rt_priority=rt_priority).run(
        timeout=duration * 20 + 120)
    if outcome.result is None:
        raise RuntimeError(f'no verdict: {outcome.cause}')
    started = float(STAMP.search(outcome.logs['plant_sim']).group(1))
    finished = (run_dir / 'result.json').stat().st_mtime
    dropped = 0
    if bag is not None:
        counts = {topic.name: topic.count for topic in info(bag).topics}
        dropped = round(duration / setup.plant.config.dt) + 1 - counts[T.JOINT_STATES.resolved()]
    return duration / (finished - started), dropped


def realtime(duration: float, run_dir: Path, rt_priority: int = 0) -> dict:
    setup = episode_setup(replace(sample_scenario(np.random.default_rng(0)), duration=duration))
    stats = run_dir / 'plant_stats.json'
    graph = EpisodeGraph(setup, run_dir, mode='realtime', rt_priority=rt_priority,
                         node_params={'plant_sim': (f'stats_file:={stats}',)})
    outcome = graph.run(timeout=duration * 3 + 60)
    if outcome.result is None:
        raise RuntimeError(f'no verdict: {outcome.cause}')
    return json.loads(stats.read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--duration', type=float, default=60.0, help='sim seconds per episode')
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--rt-priority', type=int, default=0, metavar='N',
                        help='SCHED_FIFO priority of the control loop (default 0: off)')
    args = parser.parse_args()
    rt = args.rt_priority
    print(f'machine: {describe()}; {datetime.now():%Y-%m-%d %H:%M}; '
          + (f'SCHED_FIFO {rt} / {rt - 10}' if rt else 'default scheduling'))
    with tempfile.TemporaryDirectory() as tmp:
        factors = [lockstep(args.duration, Path(tmp) / f'lockstep{i}', rt_priority=rt)[0]
                   for i in range(args.repeats)]
        median = statistics.median(factors)
        print(f'lockstep: {args.duration:.0f} s episodes, median {median:.1f}x real time '
              f'(runs: {", ".join(f"{f:.1f}" for f in factors)})')
        recorded = [lockstep(args.duration, Path(tmp) / f'recorded{i}', record=True,
                             rt_priority=rt) for i in range(args.repeats)]
        with_bag = statistics.median(factor for factor, _ in recorded)
        print(f'recorder: lockstep median {with_bag:.1f}x real time while recording, overhead '
              f'{(median / with_bag - 1) * 100:.0f} % of the episode wall time; ticks missing '
              f'from the bags: {", ".join(str(dropped) for _, dropped in recorded)}')
        stats = realtime(args.duration, Path(tmp) / 'realtime', rt)
    latencies = np.array(stats['latencies_s']) * 1e3
    print(f'realtime: {args.duration:.0f} s at 100 Hz, {stats["ticks"]} ticks, state->effort '
          f'latency p50 {np.percentile(latencies, 50):.2f} ms, p99 '
          f'{np.percentile(latencies, 99):.2f} ms, deadline misses {stats["deadline_misses"]} '
          f'(ticks {stats["missed_ticks"][:10]}), '
          f'safe hold: {stats["safe_hold"]}')


if __name__ == '__main__':
    main()
