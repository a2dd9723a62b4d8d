"""Faults injected into the episode graph, and what must hold after each (``RELIABILITY.md``).

Shared by ``test_graph_faults.py``, ``test_fault_matrix.py`` (a short seeded sample) and
``benchmarks/fault_matrix.py`` (the whole matrix). A trial runs one near-goal episode as the
graph, recording (so that the recorder is one of its nodes), SIGKILLs one node once ``/clock``
reaches a chosen tick, and checks, in :func:`check`:

- the launcher names the node: ``lost`` is it, ``cause`` is ``node <name> exited with code -9``,
  and the exit code ``spacegnc launch`` would give is 3;
- the monitor reports it, ``lost_node:<name>`` (unless the monitor is the one killed);
- realtime, a node on the effort path (``nav_noise``, ``ctc_controller``): the plant is in its
  safe hold, engaged at most ``deadline_ticks`` (3) ticks after the last tick an effort came
  for (the plant's stats file); one it was in before the kill (a missed deadline under load)
  counts, and is reported;
- no process of the graph is left, and the others stopped cleanly (no traceback in their logs);
- nothing the graph's nodes held in ``/dev/shm`` is left: no participant segment
  (``fastrtps_<16 hex>`` and its ``_el``), no lock of the domain's ports still held. Port files
  (``fastrtps_port<N>`` and their mutex) are Fast DDS's cache of a port, kept after a clean exit
  too and taken over by the next participant on the port; ports outside the domain's range
  (``fastrtps_port70xx``) are shared by every domain, and another graph may hold one next:
  unlocked ones are counted in ``ports_left``, not a failure;
- the bag reads: closed, or (the recorder killed) every finished chunk.

Kill ticks are drawn in 0.5-3.5 s and the episode lasts 24 s, so that the monitor's
``alive_timeout`` (5 s) runs out well before the end: a lost node ends it at once, as its
verdict.
"""

from __future__ import annotations

import json
import os
import random
import re
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import rclpy
from episode_bags import info
from episode_loop.graph import (
    LOST_NODE_EXIT,
    SHM_DIR,
    EpisodeGraph,
    GraphResult,
    check_rt_priority,
    domain_ports,
    shm_lock_held,
    shm_locks,
    shm_port,
)
from episode_loop.tasks.motion_sync import episode_setup
from episodes import near_goal
from spacegnc_util.ros import topics as T
from spacegnc_util.ros.conversions import ns_from_stamp

#: Every node of a recorded episode, the plant (the clock) and the recorder included.
NODES = ('plant_sim', 'target_sim', 'nav_noise', 'ctc_controller', 'guidance',
         'state_publisher', 'episode_monitor', 'recorder')
MODES = ('lockstep', 'realtime')
#: Nodes whose death stops the plant's efforts: in realtime the safe hold must follow.
EFFORT_PATH = ('nav_noise', 'ctc_controller')
DEADLINE_TICKS = 3                  # plant_sim's deadline_ticks
DT = 0.01                           # control period, s
DURATION = 24.0                     # s of episode, a whole number of 0.3 s guidance periods
KILL_TICKS = (50, 350)              # the window a kill tick is drawn in
SAFE_HOLD = re.compile(r'\[ERROR\] \[(\d+\.\d+)\] \[plant_sim\]: safe hold at t = ')
LOST_NODE = re.compile(r'\[ERROR\] \[(\d+\.\d+)\] \[episode_monitor\]: lost node ')


def kill_tick(seed: int, victim: str, mode: str, repeat: int) -> int:
    """The tick trial ``repeat`` of ``victim`` in ``mode`` kills at, drawn from ``seed``."""
    return random.Random(f'{seed}:{victim}:{mode}:{repeat}').randint(*KILL_TICKS)


def fifo_priority(priority: int = 50) -> int:
    """``priority`` where SCHED_FIFO is allowed (realtime meets its deadlines here only under
    it: ``benchmarks/README.md``), else 0."""
    try:
        check_rt_priority(priority)
    except ValueError:
        return 0
    return priority


def wait_for_sim_time(domain_id: int, seconds: float, timeout: float = 120.0,
                      abandon: threading.Event | None = None) -> float:
    """Block until the graph's /clock reaches ``seconds``; the clock then (s)."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('fault_injector', context=context)
    now = [0.0]
    T.subscription(node, T.CLOCK, lambda m: now.__setitem__(0, ns_from_stamp(m.clock) / 1e9))
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while now[0] < seconds:
            assert time.monotonic() < deadline, 'the graph never got going'
            assert abandon is None or not abandon.is_set(), 'the graph ended before the kill'
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return now[0]


def run_killing(graph: EpisodeGraph, victim: str, seconds: float,
                timeout: float = 120.0) -> tuple[GraphResult, float, float, dict[str, set[str]]]:
    """Run ``graph``, SIGKILL ``victim`` once /clock reaches ``seconds``: the outcome, the sim
    time and the wall time (``time.time()``) of the kill, and what each node held in /dev/shm
    just before it."""
    outcome: dict[str, GraphResult] = {}
    ended = threading.Event()

    def run() -> None:
        try:
            outcome['r'] = graph.run(timeout=timeout)
        finally:
            ended.set()

    runner = threading.Thread(target=run, daemon=True)
    runner.start()
    held: dict[str, set[str]] = {}
    try:
        killed_at = wait_for_sim_time(graph.domain_id, seconds, abandon=ended)
        held = {name: shm_locks(pid) for name, pid in graph.pids.items()}
    finally:
        kill_wall = time.time()
        try:
            os.kill(graph.pids[victim], signal.SIGKILL)
        except (KeyError, ProcessLookupError):
            pass
        runner.join(timeout=timeout)
    assert not runner.is_alive() and 'r' in outcome, 'the launcher did not end'
    return outcome['r'], killed_at, kill_wall, held


@dataclass
class Trial:
    """One kill and what was seen after it."""

    victim: str
    mode: str
    tick: int                            # drawn
    killed_at: float = 0.0               # the sim time of the kill, s
    wall: float = 0.0                    # the trial's wall time, s
    failures: list[str] = field(default_factory=list)
    held_ticks: int | None = None        # realtime: ticks run on the last effort before the hold
    hold_ms: float | None = None         # ... and wall ms from the kill to it (< 0: before)
    ports_left: int = 0
    reported_s: float | None = None      # wall s from the kill to the monitor's "lost node"

    @property
    def passed(self) -> bool:
        return not self.failures

    @property
    def hold(self) -> str:
        """How the safe hold came ('' where none was looked for)."""
        if self.held_ticks is None:
            return ''
        if self.hold_ms is not None and self.hold_ms < 0:
            return 'in its safe hold before the kill (a missed deadline)'
        return f'safe hold {self.held_ticks} ticks after the last effort, {self.hold_ms:.0f} ms ' \
            'after the kill'


def run_trial(victim: str, mode: str, tick: int, run_dir: Path,
              rt_priority: int = 0) -> Trial:
    """One episode with ``victim`` SIGKILLed at ``tick``, checked (see the module docstring)."""
    start = time.monotonic()
    stats = run_dir / 'plant_stats.json'
    graph = EpisodeGraph(episode_setup(near_goal(duration=DURATION)), run_dir, mode=mode,
                         record=run_dir / 'bag', rt_priority=rt_priority if mode == 'realtime'
                         else 0, node_params={'plant_sim': (f'stats_file:={stats}',)})
    trial = Trial(victim, mode, tick)
    try:
        outcome, trial.killed_at, kill_wall, held = run_killing(graph, victim, tick * DT)
    except AssertionError as exc:
        trial.failures.append(f'trial: {exc}')
        trial.wall = time.monotonic() - start
        return trial
    check(trial, graph, outcome, kill_wall, held, stats, run_dir / 'bag')
    trial.wall = time.monotonic() - start
    return trial


def check(trial: Trial, graph: EpisodeGraph, outcome: GraphResult, kill_wall: float,
          held: dict[str, set[str]], stats: Path, bag: Path) -> None:
    """Append to ``trial.failures`` each promise the outcome breaks."""
    victim, fail = trial.victim, trial.failures.append
    if outcome.lost != victim or outcome.cause != f'node {victim} exited with code -9':
        fail(f'launcher: lost {outcome.lost!r}, cause {outcome.cause!r}')
    if outcome.exit_code != LOST_NODE_EXIT:
        fail(f'exit code {outcome.exit_code}, not {LOST_NODE_EXIT}')
    result = outcome.result
    reported = LOST_NODE.search(outcome.logs.get('episode_monitor', ''))
    trial.reported_s = float(reported.group(1)) - kill_wall if reported else None
    if victim != 'episode_monitor':
        if result is None or result['cause'] != f'lost_node:{victim}':
            fail(f'monitor: {None if result is None else result["cause"]!r}')
    if trial.mode == 'realtime' and victim in EFFORT_PATH:
        _safe_hold(trial, stats, outcome.logs.get('plant_sim', ''), kill_wall)
    crashed = sorted(name for name, log in outcome.logs.items()
                     if name != victim and 'Traceback (most recent call last)' in log)
    if crashed:                          # the rest must stop cleanly when told to
        fail(f'traceback in {", ".join(crashed)}')
    alive = [name for name, pid in graph.pids.items() if _alive(pid)]
    if alive:
        fail(f'processes left: {", ".join(alive)}')
    locks = set().union(*held.values()) if held else set()
    segments = [name[:-3] for name in locks if shm_port(name) is None]
    left = [name for name in segments
            if (SHM_DIR / name).exists() or (SHM_DIR / f'{name}_el').exists()]
    if left:
        fail(f'shared memory left: {", ".join(sorted(left))}')
    # Ports outside the graph's domain (``fastrtps_port70xx``) are shared by every domain's
    # participants: another graph may hold one now, rightly.
    ours = domain_ports(graph.domain_id)
    judged = [name for name in locks if shm_port(name) is None or shm_port(name) in ours]
    still_held = [name for name in judged if shm_lock_held(name)]
    if still_held:
        fail(f'locks still held: {", ".join(sorted(still_held))}')
    trial.ports_left = sum(shm_lock_held(name) is False for name in locks
                           if shm_port(name) is not None)
    try:
        summary = info(bag)
        if victim != 'recorder' and not summary.complete:
            fail(f'bag: {summary.problem}')
    except ValueError as exc:
        fail(f'bag: {exc}')


def _safe_hold(trial: Trial, stats: Path, plant_log: str, kill_wall: float) -> None:
    """How the plant's safe hold came (its stats file, its log); a failure when it did not,
    or later than ``DEADLINE_TICKS`` ticks after the last effort."""
    try:
        data = json.loads(stats.read_text())
    except (OSError, ValueError) as exc:
        trial.failures.append(f'safe hold: no plant stats ({exc})')
        return
    hold, last = data.get('safe_hold_tick'), data.get('last_effort_tick', -1)
    if not data.get('safe_hold') or hold is None:
        trial.failures.append('safe hold: never engaged')
        return
    trial.held_ticks = max(0, hold - last - 1)      # ticks run on the last effort
    logged = SAFE_HOLD.search(plant_log)
    trial.hold_ms = (float(logged.group(1)) - kill_wall) * 1e3 if logged else None
    if trial.held_ticks > DEADLINE_TICKS:
        trial.failures.append(f'safe hold: {trial.held_ticks} ticks after the last effort '
                              f'(tick {last}), deadline {DEADLINE_TICKS}')


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True
