"""Where a campaign's batches run: local worker processes, or the workers of a Ray cluster.

Both run :func:`execute` on one batch of :class:`RunSpec` and hand back its rows as batches
finish, in completion order, taking the batches from an iterator as they go (a bounded number in
flight). A worker imports the system once (its first batch) and keeps it; a run that raises
becomes a failed row with its traceback, never a lost campaign.

A worker that dies (SIGKILL, the OOM killer, a crash in native code) loses only the batch it was
running: the local pool sees its process end (its sentinel) before any rows came back, starts a
new worker and hands the batch to the next free one; Ray retries the task on another worker
(``max_retries``). A batch whose worker dies :data:`RETRIES` + 1 times is given up as failed rows
(cause ``error``, the reason as traceback), so a run that kills every worker it lands on cannot
stall the campaign. A batch's rows are handed back once, when its worker sends them: none is
recorded twice.

Local workers die with their campaign: each asks the kernel for SIGKILL when the process that
started it dies (``prctl(PR_SET_PDEATHSIG)`` on Linux, :func:`die_with_parent`), so a campaign
killed by SIGKILL (no ``finally`` runs) leaves no worker finishing its run. They talk to the
campaign over one pipe each (no queue, lock or named semaphore to leak). The graph nodes a
``ros`` run starts do the same with their worker (``episode_loop.graph``).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import time
import traceback
from collections import deque
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess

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


#: How many times a batch whose worker died is handed to another worker before it is given up.
RETRIES = 2


def lost_rows(runs: Sequence[RunSpec], reason: str) -> list[dict]:
    """The failed rows of a batch that no worker could finish (``reason`` as its traceback)."""
    return [{'run': spec.index, 'success': False, 'cause': 'error',
             'traceback': f'lost: {reason}'} for spec in runs]


def _serve(connection: Connection, system_name: str, parent: int) -> None:
    """A local worker: run each batch the campaign sends, send back its rows; end on None (or
    on Ctrl-C, after the run in progress has stopped its graph)."""
    die_with_parent(parent)
    try:
        while (batch := connection.recv()) is not None:
            connection.send(execute(system_name, batch))
    except (KeyboardInterrupt, EOFError):
        pass


@dataclass
class _Worker:
    """One local worker process, its end of the pipe and the batch it runs (None: idle)."""

    process: BaseProcess
    connection: Connection
    batch: list[RunSpec] | None = None

    def give(self, batch: list[RunSpec] | None) -> None:
        """Send it ``batch`` (None: the end)."""
        self.batch = batch
        try:
            self.connection.send(batch)
        except OSError:      # it died since the last look: its sentinel says so next
            pass

    def rows(self) -> list[dict] | None:
        """Its batch's rows if they came (also those sent just before the process ended)."""
        try:
            return self.connection.recv() if self.connection.poll() else None
        except (EOFError, OSError):
            return None

    def death(self) -> str:
        """How the process ended, for the log line and a lost row."""
        self.process.join(timeout=5.0)
        code = self.process.exitcode
        if code is not None and code < 0:
            try:
                name = signal.Signals(-code).name
            except ValueError:                      # a real-time signal has no name
                name = f'signal {-code}'
            return f'worker pid {self.process.pid} killed by {name}'
        return f'worker pid {self.process.pid} exited with code {code}'

    def stop(self, grace: float) -> None:
        """End it: None to an idle one; SIGINT to a busy one (its graph stops cleanly), then
        SIGKILL after ``grace`` seconds."""
        if self.process.is_alive():
            if self.batch is None:
                self.give(None)
            else:
                os.kill(self.process.pid, signal.SIGINT)
        self.process.join(timeout=grace)
        if self.process.is_alive():
            self.process.kill()
            self.process.join()
        self.connection.close()


class LocalPool:
    """``size`` local worker processes that outlive none of their batches' deaths: a worker
    that dies is replaced and its batch handed to the next free one (module docstring)."""

    def __init__(self, system_name: str, size: int, retries: int = RETRIES) -> None:
        self.system_name, self.size, self.retries = system_name, size, retries
        self._context = multiprocessing.get_context()
        self._workers: list[_Worker] = []
        self._redo: deque[list[RunSpec]] = deque()     # batches whose worker died: first
        self._deaths: dict[int, int] = {}             # a batch's first run -> workers lost

    def run(self, batches: Iterable[Sequence[RunSpec]]) -> Iterator[list[dict]]:
        """Each batch's rows, in completion order; stops every worker when done or closed."""
        pending = iter(batches)

        def next_batch() -> list[RunSpec] | None:
            if self._redo:
                return self._redo.popleft()
            batch = next(pending, None)
            return None if batch is None else list(batch)

        try:
            while True:
                for worker in self._workers:
                    if worker.batch is None and (batch := next_batch()) is not None:
                        worker.give(batch)
                while len(self._workers) < self.size and (batch := next_batch()) is not None:
                    self._start().give(batch)
                busy = [worker for worker in self._workers if worker.batch is not None]
                if not busy:
                    return
                ready = set(wait([w.connection for w in busy]
                                 + [w.process.sentinel for w in busy]))
                for worker in busy:
                    if worker.connection not in ready and worker.process.sentinel not in ready:
                        continue
                    if (rows := worker.rows()) is not None:
                        worker.batch = None
                        yield rows
                    elif worker.process.sentinel in ready:
                        yield from self._lost(worker)
        finally:
            for worker in self._workers:
                worker.stop(grace=15.0)
            self._workers.clear()

    def _start(self) -> _Worker:
        ours, theirs = self._context.Pipe()
        process = self._context.Process(target=_serve, name='spacegnc-mc-worker', daemon=True,
                                        args=(theirs, self.system_name, os.getpid()))
        process.start()
        theirs.close()
        self._workers.append(_Worker(process, ours))
        return self._workers[-1]

    def _lost(self, worker: _Worker) -> Iterator[list[dict]]:
        """A worker died with its batch: redo the batch, or give it up after ``retries``."""
        batch, reason = worker.batch, worker.death()
        worker.connection.close()
        self._workers.remove(worker)
        key = batch[0].index
        self._deaths[key] = attempts = self._deaths.get(key, 0) + 1
        runs = ', '.join(str(spec.index) for spec in batch)
        if attempts <= self.retries:
            print(f'campaign: {reason} during run(s) {runs}: redoing them', file=sys.stderr,
                  flush=True)
            self._redo.append(batch)
        else:
            print(f'campaign: {reason} during run(s) {runs} ({attempts} workers lost on them): '
                  'given up as failed', file=sys.stderr, flush=True)
            yield lost_rows(batch, f'{reason}; {attempts} workers died running this batch')


def run_local(system_name: str, batches: Iterable[Sequence[RunSpec]],
              workers: int) -> Iterator[list[dict]]:
    """Batches on ``workers`` local processes (at most ``workers`` batches in flight), each
    worker killed by the kernel if this process dies, a dead one replaced (:class:`LocalPool`)."""
    return LocalPool(system_name, workers).run(batches)


def run_ray(system_name: str, batches: Iterable[Sequence[RunSpec]],
            address: str) -> Iterator[list[dict]]:
    """Batches as Ray tasks on the cluster at ``address`` (``auto``: the running one, or the
    instance this process already started with ``ray.init``); one CPU per task, at most two
    tasks per cluster CPU in flight. A task whose worker dies is retried by Ray on another
    (``max_retries``); one lost :data:`RETRIES` + 1 times becomes failed rows."""
    import ray  # only campaigns that ask for a cluster pay for importing Ray
    if not ray.is_initialized():
        try:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise ValueError(f'ray: cannot join the cluster at {address!r}: {exc}') from None
    # max_retries: on a worker's death only (an exception in execute is a row, not a retry).
    task = ray.remote(num_cpus=1, max_retries=RETRIES)(execute)
    lost = (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError,
            ray.exceptions.ObjectLostError, ray.exceptions.OutOfMemoryError)
    limit = max(1, 2 * int(ray.cluster_resources().get('CPU', 1)))
    pending = iter(batches)
    running: dict = {}                  # task's ObjectRef -> its batch
    try:
        while True:
            while len(running) < limit and (batch := next(pending, None)) is not None:
                running[task.remote(system_name, batch)] = batch
            if not running:
                return
            (ref,), _ = ray.wait(list(running), num_returns=1)
            batch = running.pop(ref)
            try:
                rows = ray.get(ref)
            except lost as exc:
                reason = str(exc).strip().splitlines()[0] if str(exc).strip() else repr(exc)
                print(f'campaign: a Ray task died {RETRIES + 1} times on run(s) '
                      f'{", ".join(str(spec.index) for spec in batch)}: given up as failed',
                      file=sys.stderr, flush=True)
                rows = lost_rows(batch, f'Ray: {type(exc).__name__}: {reason}')
            yield rows
    finally:
        for ref in running:
            ray.cancel(ref)
