"""Campaign throughput: in-process episodes on 1 and 2 workers, and the per-run overhead of the
ROS backend and of Ray.

1. ``--episodes`` motion-synchronisation episodes of ``--duration`` s (default 100 x 420 s, the
   issue's goal: under 60 s on 2 workers) in process on 1 and 2 local workers, ``--repeats``
   times each: median wall time and the 1 -> 2 scaling. Fewer episodes are extrapolated
   linearly to 100 and labelled so.
2. ROS backend: one run of 10 s and one of 30 s; the fit ``wall = overhead + duration / rate``
   gives the per-run overhead (processes, discovery, shut-down) and the lockstep rate.
3. Ray: the same short in-process campaign on a local Ray instance (2 CPUs) and on 2 local
   workers; the difference per run is Ray's overhead (``ray.init`` reported apart).

Wall times are of the runs alone (no report). Campaign folders are temporary.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/campaign_throughput.py
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import ray
from machine import describe
from monte_carlo.campaign import Options, load_campaign, run_campaign


def campaign_wall(duration: float, runs: int, **options: object) -> float:
    """Wall seconds of the runs of one fresh campaign (no report)."""
    spec = load_campaign('motion_sync', values={'duration': duration})
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_campaign(spec, Path(out), Options(runs=runs, progress=False, report=False,
                                              **options))
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--episodes', type=int, default=100)
    parser.add_argument('--duration', type=float, default=420.0)
    parser.add_argument('--repeats', type=int, default=1)
    parser.add_argument('--short', type=float, default=10.0,
                        help='episode length of the Ray comparison, s')
    parser.add_argument('--short-runs', type=int, default=8)
    args = parser.parse_args()
    print(describe())
    label = '' if args.episodes == 100 else \
        f' (measured {args.episodes}, extrapolated linearly to 100)'
    walls = {}
    for workers in (1, 2):
        runs = [campaign_wall(args.duration, args.episodes, workers=workers)
                for _ in range(args.repeats)]
        walls[workers] = statistics.median(runs)
        print(f'inproc, {workers} worker(s): {args.episodes} x {args.duration:.0f} s episodes in '
              f'{walls[workers]:.1f} s (median of {args.repeats}; runs '
              f'{", ".join(f"{w:.1f}" for w in runs)}); 100 episodes: '
              f'{walls[workers] * 100 / args.episodes:.1f} s{label}')
    print(f'scaling 1 -> 2 workers: {walls[1] / walls[2]:.2f}x (goal >= 1.8x); '
          f'100 episodes on 2 workers: {walls[2] * 100 / args.episodes:.1f} s (goal < 60 s)'
          f'{label}')

    ros = {d: campaign_wall(d, 1, backend='ros', workers=1) for d in (10.0, 30.0)}
    rate = 20.0 / (ros[30.0] - ros[10.0])
    overhead = ros[10.0] - 10.0 / rate
    print(f'ros backend: 10 s run {ros[10.0]:.1f} s wall, 30 s run {ros[30.0]:.1f} s wall: '
          f'{overhead:.1f} s per-run overhead, lockstep {rate:.2f}x real time')

    local = campaign_wall(args.short, args.short_runs, workers=2)
    start = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address='127.0.0.1',
             log_to_driver=False)
    init = time.perf_counter() - start
    try:
        on_ray = campaign_wall(args.short, args.short_runs, ray='auto')
    finally:
        ray.shutdown()
    print(f'ray: {args.short_runs} x {args.short:.0f} s episodes in {on_ray:.2f} s on a local '
          f'instance (2 CPUs) vs {local:.2f} s on 2 local workers: '
          f'{(on_ray - local) / args.short_runs * 1000:.0f} ms per run overhead (the local '
          f"figure includes starting its processes; ray.init, {init:.1f} s, started Ray's)")


if __name__ == '__main__':
    main()
