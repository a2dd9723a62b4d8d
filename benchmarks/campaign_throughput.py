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

Wall times are of the runs alone (no report); the cores the local workers got (their CPU seconds
over the wall time) say how much of the machine the campaign had. Campaign folders are temporary.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/campaign_throughput.py
"""

from __future__ import annotations

import argparse
import resource
import statistics
import tempfile
import time
from pathlib import Path

import ray
from machine import describe
from monte_carlo.campaign import Options, load_campaign, run_campaign


def campaign_wall(duration: float, runs: int, **options: object) -> tuple[float, float]:
    """Wall seconds of the runs of one fresh campaign (no report), and the CPU seconds its
    local worker processes used (0 for Ray, whose workers are not our children)."""
    spec = load_campaign('motion_sync', values={'duration': duration})
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_campaign(spec, Path(out), Options(runs=runs, progress=False, report=False,
                                              **options))
        wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--episodes', type=int, default=100)
    parser.add_argument('--duration', type=float, default=420.0)
    parser.add_argument('--repeats', type=int, default=1)
    parser.add_argument('--short', type=float, default=10.0,
                        help='episode length of the Ray comparison, s')
    parser.add_argument('--short-runs', type=int, default=8)
    parser.add_argument('--parts', default='inproc,ros,ray',
                        help='comma-separated subset of inproc, ros, ray')
    args = parser.parse_args()
    print(describe())
    label = '' if args.episodes == 100 else \
        f' (measured {args.episodes}, extrapolated linearly to 100)'
    walls = {}
    for workers in (1, 2) if 'inproc' in args.parts else ():
        runs = [campaign_wall(args.duration, args.episodes, workers=workers)
                for _ in range(args.repeats)]
        walls[workers] = statistics.median(wall for wall, _ in runs)
        cores = statistics.median(cpu / wall for wall, cpu in runs)
        print(f'inproc, {workers} worker(s): {args.episodes} x {args.duration:.0f} s episodes in '
              f'{walls[workers]:.1f} s (median of {args.repeats}; runs '
              f'{", ".join(f"{wall:.1f}" for wall, _ in runs)}); 100 episodes: '
              f'{walls[workers] * 100 / args.episodes:.1f} s{label}; the workers got '
              f'{cores:.2f} cores on average (their CPU seconds / wall)')
    if walls:
        print(f'scaling 1 -> 2 workers: {walls[1] / walls[2]:.2f}x (goal >= 1.8x); '
              f'100 episodes on 2 workers: {walls[2] * 100 / args.episodes:.1f} s (goal < 60 s)'
              f'{label}')
    if 'ros' in args.parts:
        ros = {d: campaign_wall(d, 1, backend='ros', workers=1)[0] for d in (10.0, 30.0)}
        rate = 20.0 / (ros[30.0] - ros[10.0])
        overhead = ros[10.0] - 10.0 / rate
        print(f'ros backend: 10 s run {ros[10.0]:.1f} s wall, 30 s run {ros[30.0]:.1f} s wall: '
              f'{overhead:.1f} s per-run overhead, lockstep {rate:.2f}x real time')
    if 'ray' in args.parts:
        ray_overhead(args.short, args.short_runs)


def ray_overhead(duration: float, runs: int) -> None:
    """The same short campaign on 2 local workers and on a local Ray instance."""
    local = campaign_wall(duration, runs, workers=2)[0]
    start = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address='127.0.0.1',
             log_to_driver=False)
    init = time.perf_counter() - start
    try:
        on_ray = campaign_wall(duration, runs, ray='auto')[0]
    finally:
        ray.shutdown()
    print(f'ray: {runs} x {duration:.0f} s episodes in {on_ray:.2f} s on a local '
          f'instance (2 CPUs) vs {local:.2f} s on 2 local workers: '
          f'{(on_ray - local) / runs * 1000:.0f} ms per run overhead (the local '
          f"figure includes starting its processes; ray.init, {init:.1f} s, started Ray's)")


if __name__ == '__main__':
    main()
