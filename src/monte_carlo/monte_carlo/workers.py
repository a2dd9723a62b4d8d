"""Where a campaign's batches run: local worker processes, or the workers of a Ray cluster.

Both run :func:`execute` on one batch of :class:`RunSpec` and hand back its rows as batches
finish, in completion order, taking the batches from an iterator as they go (a bounded number in
flight). A worker imports the system once (its first batch) and keeps it; a run that raises
becomes a failed row with its traceback, never a lost campaign.

Local workers die with their campaign: each asks the kernel for SIGKILL when the process that
started it dies (``prctl(PR_SET_PDEATHSIG)`` on Linux, :func:`die_with_parent`), so a campaign
killed by SIGKILL (no ``finally`` runs) leaves no worker finishing its run, and the
multiprocessing resource tracker, whose pipe the workers hold, exits with them. The graph
nodes a ``ros`` run starts do the same with their worker (``episode_loop.graph``).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import time
import traceback
from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from .core.scenario_file import RunSpec
from .core.systems import get_system


def execute(system_name: str, runs: Sequence[RunSpec]) -> list[dict]:
    """Run one batch; every run gets exactly one row (``wall_s`` included).

    A batch that raises is retried one run at a time, so only the run that raises is lost: it
    becomes ``{'success': False, 'cause': 'error', 'traceback': ...}``.
    """
    system = get_system(system_name)
    start = time.perf_counter()
    try:
        rows = list(system.run_batch(runs))
    except Exception:
        if len(runs) > 1:
            return [row for spec in runs for row in execute(system_name, [spec])]
        return [{'run': runs[0].index, 'success': False, 'cause': 'error',
                 'traceback': traceback.format_exc(), 'wall_s': time.perf_counter() - start}]
    wall = (time.perf_counter() - start) / max(1, len(runs))
    by_run = {row['run']: row for row in rows}
    for spec in runs:
        by_run.setdefault(spec.index, {'run': spec.index, 'success': False, 'cause': 'error',
                                       'traceback': f'{system_name} returned no row'})
        by_run[spec.index].setdefault('wall_s', wall)
    return [by_run[spec.index] for spec in runs]


PR_SET_PDEATHSIG = 1


def die_with_parent(parent: int, signum: int = signal.SIGKILL) -> None:
    """Have the kernel send ``signum`` to this process when its parent (the thread that forked
    it) dies; if ``parent`` is already gone, die now. A no-op off Linux."""
    if not sys.platform.startswith('linux'):
        return
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_PDEATHSIG, int(signum), 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), 'prctl(PR_SET_PDEATHSIG) failed')
    if os.getppid() != parent:          # the parent died before the prctl: too late to ask
        os.kill(os.getpid(), signum)


def run_local(system_name: str, batches: Iterable[Sequence[RunSpec]],
              workers: int) -> Iterator[list[dict]]:
    """Batches on ``workers`` local processes (at most ``workers`` batches in flight), each
    worker killed by the kernel if this process dies."""
    with ProcessPoolExecutor(max_workers=workers, initializer=die_with_parent,
                             initargs=(os.getpid(),)) as pool:
        pending = iter(batches)
        running = set()
        try:
            while True:
                while len(running) < workers and (batch := next(pending, None)) is not None:
                    running.add(pool.submit(execute, system_name, batch))
                if not running:
                    return
                finished, running = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield future.result()
        except BrokenProcessPool:
            raise RuntimeError('a worker process died (killed, or crashed in native code); '
                               'finished runs are saved: continue with --resume') from None
        finally:
            for future in running:
                future.cancel()


def run_ray(system_name: str, batches: Iterable[Sequence[RunSpec]],
            address: str) -> Iterator[list[dict]]:
    """Batches as Ray tasks on the cluster at ``address`` (``auto``: the running one, or the
    instance this process already started with ``ray.init``); one CPU per task, at most two
    tasks per cluster CPU in flight."""
    import ray  # only campaigns that ask for a cluster pay for importing Ray
    if not ray.is_initialized():
        try:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise ValueError(f'ray: cannot join the cluster at {address!r}: {exc}') from None
    task = ray.remote(num_cpus=1)(execute)
    limit = max(1, 2 * int(ray.cluster_resources().get('CPU', 1)))
    pending = iter(batches)
    running: list = []
    try:
        while True:
            while len(running) < limit and (batch := next(pending, None)) is not None:
                running.append(task.remote(system_name, batch))
            if not running:
                return
            finished, running = ray.wait(running, num_returns=1)
            yield ray.get(finished[0])
    finally:
        for ref in running:
            ray.cancel(ref)
