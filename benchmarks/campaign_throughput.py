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
over the wall time) say how much of the machine the campaign had. On a shared machine the wall
time measures the other jobs as much as ours, so the scaling is also given in CPU seconds, which
a loaded machine cannot hide: the 1-worker campaign's CPU seconds over the CPU seconds of the
busier of the 2 workers (what the 2-worker wall time would be with a core each): imbalance,
per-worker start-up and any work duplicated across workers lower it; contention between the
cores (caches, memory) lengthens the CPU seconds too, so it shows as well. Also: the start-up of
one worker (a fresh interpreter importing and loading the system, as a worker does on its first
batch), wall and CPU. Campaign folders are temporary.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/campaign_throughput.py
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import ray
from machine import describe
from monte_carlo import workers as local_workers
from monte_carlo.campaign import Options, load_campaign, run_campaign


def reporting_cpu(serve: Callable, directory: Path) -> Callable:
    """``serve`` (a local worker's loop) that writes its process's CPU seconds to
    ``directory/<pid>`` when it ends: the pool forks its workers, so they run this wrapper."""
    def wrapper(*args: object) -> None:
        try:
            serve(*args)
        finally:
            times = os.times()
            (directory / str(os.getpid())).write_text(repr(times.user + times.system))
    return wrapper


def campaign_wall(duration: float, runs: int,
                  **options: object) -> tuple[float, float, list[float]]:
    """Wall seconds of the runs of one fresh campaign (no report), the CPU seconds its local
    worker processes used (0 for Ray, whose workers are not our children) and each local
    worker's own CPU seconds."""
    spec = load_campaign('motion_sync', values={'duration': duration})
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    serve = local_workers._serve
    with tempfile.TemporaryDirectory() as out, tempfile.TemporaryDirectory() as cpu_dir:
        local_workers._serve = reporting_cpu(serve, Path(cpu_dir))
        try:
            start = time.perf_counter()
            run_campaign(spec, Path(out), Options(runs=runs, progress=False, report=False,
                                                  **options))
            wall = time.perf_counter() - start
        finally:
            local_workers._serve = serve
        per_worker = [float(path.read_text()) for path in Path(cpu_dir).iterdir()]
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            sorted(per_worker, reverse=True))


WORKER_START = ('from monte_carlo.core.systems import get_system; '
                "get_system('motion_sync')")


def worker_startup(repeats: int) -> tuple[float, float]:
    """Median wall and CPU seconds of a fresh interpreter that loads the motion_sync system
    (its imports: Pinocchio, the cores, the guidance laws), as a worker does once."""
    walls, cpus = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([sys.executable, '-c', WORKER_START], check=True)
        walls.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--episodes', type=int, default=100)
    parser.add_argument('--duration', type=float, default=420.0)
    parser.add_argument('--repeats', type=int, default=1)
    parser.add_argument('--short', type=float, default=10.0,
                        help='episode length of the Ray comparison, s')
    parser.add_argument('--short-runs', type=int, default=8)
    parser.add_argument('--parts', default='startup,inproc,ros,ray',
                        help='comma-separated subset of startup, inproc, ros, ray')
    args = parser.parse_args()
    print(describe())
    label = '' if args.episodes == 100 else \
        f' (measured {args.episodes}, extrapolated linearly to 100)'
    if 'startup' in args.parts:
        wall, cpu = worker_startup(args.repeats)
        print(f'worker start-up (fresh interpreter, motion_sync system loaded): {wall:.2f} s '
              f'wall, {cpu:.2f} s CPU (median of {args.repeats})')
    walls, busiest, cpu_total = {}, {}, {}
    if 'inproc' in args.parts:
        campaign_wall(0.3, 1, workers=1)     # warm-up: the first campaign's lazy imports
    for workers in (1, 2) if 'inproc' in args.parts else ():
        runs = [campaign_wall(args.duration, args.episodes, workers=workers)
                for _ in range(args.repeats)]
        walls[workers] = statistics.median(run[0] for run in runs)
        cores = statistics.median(run[1] / run[0] for run in runs)
        cpu_total[workers] = statistics.median(sum(run[2]) for run in runs)
        busiest[workers] = statistics.median(run[2][0] for run in runs)
        print(f'inproc, {workers} worker(s): {args.episodes} x {args.duration:.0f} s episodes in '
              f'{walls[workers]:.1f} s (median of {args.repeats}; runs '
              f'{", ".join(f"{run[0]:.1f}" for run in runs)}); 100 episodes: '
              f'{walls[workers] * 100 / args.episodes:.1f} s{label}; the workers got '
              f'{cores:.2f} cores on average (their CPU seconds / wall); worker CPU seconds '
              f'{" + ".join(f"{cpu:.1f}" for cpu in runs[0][2])} '
              f'({cpu_total[workers] / args.episodes:.2f} s per episode)')
    if walls:
        print(f'scaling 1 -> 2 workers, wall: {walls[1] / walls[2]:.2f}x; in CPU seconds (1 '
              f"worker's total / the busier of 2): {cpu_total[1] / busiest[2]:.2f}x "
              f"(goal >= 1.75x); the 2 workers' balance (their total / the busier): "
              f'{cpu_total[2] / busiest[2]:.2f}x; 100 episodes on 2 workers: '
              f'{walls[2] * 100 / args.episodes:.1f} s wall{label}, '
              f'{busiest[2] * 100 / args.episodes:.1f} s with a core each')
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
