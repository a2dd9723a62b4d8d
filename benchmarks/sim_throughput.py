"""Throughput of one 420 s motion-synchronisation episode, in process, on one core.

Prints, as medians over ``--repeats`` runs, each figure beside the Pinocchio time it stands on:

- the control tick (controller + plant, ``EpisodeSim.tick``, timed tick by tick inside the
  episode) against the Pinocchio calls that tick makes (4 ABA + 4 integrate + 1 RNEA);
- the whole episode (guidance, target, monitor and GJM included) against every Pinocchio call
  of the episode (ABA, RNEA, CRBA, Coriolis, Jacobians, kinematics, integrate): the floor.

The Pinocchio time comes from a second, instrumented run of the same episode that times each
call; what the timer adds inside its own window is measured on an empty call and subtracted.
The machine is shared, so every figure is robust to being descheduled: ticks and calls are
medians of their own samples (a preempted 50 us tick would otherwise weigh milliseconds), the
episode is the thread's CPU time. Ratios pair a timed run with the instrumented run beside it.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/sim_throughput.py
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pinocchio as pin
from drl_guidance.core.classical import DlsGuidance
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.run import run_episode
from episode_loop.tasks.motion_sync import (
    Q_M0_DEG,
    MotionSyncScenario,
    episode_setup,
    sample_scenario,
)
from machine import describe

TIMED = ('aba', 'rnea', 'crba', 'computeCoriolisMatrix', 'computeFrameJacobian',
         'computeMinverse', 'forwardKinematics', 'updateFramePlacement', 'integrate')


def episode(scenario: MotionSyncScenario) -> tuple[float, float]:
    """CPU seconds of one episode, and the median seconds of its ticks."""
    guidance = DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG))
    tick, ticks = EpisodeSim.tick, []

    def timed_tick(sim: EpisodeSim) -> None:
        start = time.perf_counter()
        tick(sim)
        ticks.append(time.perf_counter() - start)

    EpisodeSim.tick = timed_tick
    try:
        start = time.thread_time()
        run_episode(episode_setup(scenario), guidance)
        cpu = time.thread_time() - start
    finally:
        EpisodeSim.tick = tick
    return cpu, statistics.median(ticks)


def pinocchio_seconds(scenario: MotionSyncScenario, overhead: float) -> tuple[float, float]:
    """Seconds of Pinocchio calls in one episode, and per tick inside ticks (medians of each
    function's calls times their number, less the timer's ``overhead`` per call)."""
    samples: dict[tuple[str, bool], list[float]] = defaultdict(list)
    in_tick = [False]

    def timed(name: str, function: Callable) -> Callable:
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                samples[name, in_tick[0]].append(time.perf_counter() - start)
        return wrapper

    tick, ticks = EpisodeSim.tick, [0]

    def flagged_tick(sim: EpisodeSim) -> None:
        in_tick[0] = True
        ticks[0] += 1
        try:
            tick(sim)
        finally:
            in_tick[0] = False

    originals = {name: getattr(pin, name) for name in TIMED}
    try:
        for name, function in originals.items():
            setattr(pin, name, timed(name, function))
        EpisodeSim.tick = flagged_tick
        run_episode(episode_setup(scenario), DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG)))
    finally:
        EpisodeSim.tick = tick
        for name, function in originals.items():
            setattr(pin, name, function)
    spent = {key: len(s) * (statistics.median(s) - overhead) for key, s in samples.items()}
    return sum(spent.values()), sum(v for (_, inside), v in spent.items() if inside) / ticks[0]


def timer_overhead(calls: int = 100_000) -> float:
    """Seconds the timing wrapper adds inside its own window, per call (median, empty call)."""
    samples = []

    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return int(*args, **kwargs)
        finally:
            samples.append(time.perf_counter() - start)

    for _ in range(calls):
        wrapper()
    return statistics.median(samples)


def calls_per_tick(scenario: MotionSyncScenario) -> str:
    """The Pinocchio calls one tick makes, e.g. '4 aba, 4 integrate, 1 rnea'."""
    sim = EpisodeSim(episode_setup(scenario))
    counts: dict[str, int] = defaultdict(int)
    originals = {name: getattr(pin, name) for name in TIMED}

    def counted(name: str, function: Callable) -> Callable:
        def wrapper(*args, **kwargs):
            counts[name] += 1
            return function(*args, **kwargs)
        return wrapper

    try:
        for name, function in originals.items():
            setattr(pin, name, counted(name, function))
        sim.tick()
    finally:
        for name, function in originals.items():
            setattr(pin, name, function)
    return ', '.join(f'{n} {name}' for name, n in counts.items())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--duration', type=float, default=420.0)
    args = parser.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})   # one core
    scenario = replace(sample_scenario(np.random.default_rng(0)), omega_trg_deg=1.0,
                       duration=args.duration)
    ticks = round(args.duration * scenario.controller_rate_hz)
    episode(replace(scenario, duration=3.0))   # warm-up
    overhead = timer_overhead()
    runs, floors = [], []
    for _ in range(args.repeats):              # each timed run beside its instrumented one
        runs.append(episode(scenario))
        floors.append(pinocchio_seconds(scenario, overhead))
    cpu = statistics.median(r[0] for r in runs)
    tick = statistics.median(r[1] for r in runs)
    floor = statistics.median(f[0] for f in floors)
    tick_floor = statistics.median(f[1] for f in floors)
    episode_ratio = statistics.median(r[0] / f[0] for r, f in zip(runs, floors, strict=True))
    tick_ratio = statistics.median(r[1] / f[1] for r, f in zip(runs, floors, strict=True))
    us = 1e6
    print(f'machine: {describe()}')
    print(f'episode: {args.duration:.0f} s simulated, {ticks} control ticks at '
          f'{scenario.controller_rate_hz:.0f} Hz, median of {args.repeats} runs')
    print(f'episode CPU time     {cpu:8.3f} s   (min {min(r[0] for r in runs):.3f}, '
          f'max {max(r[0] for r in runs):.3f})')
    print(f'real-time factor     {args.duration / cpu:8.1f} x')
    print(f'control tick         {tick * us:8.1f} us  (median tick)')
    print(f'  its pinocchio      {tick_floor * us:8.1f} us  ({calls_per_tick(scenario)}) '
          f'-> tick / its calls {tick_ratio:.2f}x')
    print(f'per control tick     {cpu / ticks * us:8.1f} us  (whole episode / ticks)')
    print(f'pinocchio floor      {floor / ticks * us:8.1f} us per tick ({floor:.3f} s of the '
          f'episode) -> episode / floor {episode_ratio:.2f}x')
    print(f'python overhead      {(cpu - floor) / ticks * us:8.1f} us per tick')
    print(f'timer correction     {overhead * 1e9:8.0f} ns per call subtracted')


if __name__ == '__main__':
    main()
