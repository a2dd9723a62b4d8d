"""Throughput of one 420 s motion-synchronisation episode, in process, on one core.

Prints, as medians over ``--repeats`` runs: wall time, simulated seconds per wall second, us per
control tick; and the same run's floor: the us per tick spent inside Pinocchio's C++ calls alone
(ABA, RNEA, CRBA, Coriolis, Jacobians, kinematics, integrate), measured by timing each call of a
second, instrumented run of the same episode. Everything above the floor is Python.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/sim_throughput.py
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace

import numpy as np
import pinocchio as pin
from drl_guidance.core.classical import DlsGuidance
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


def episode(scenario: MotionSyncScenario) -> float:
    guidance = DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG))
    start = time.perf_counter()
    run_episode(episode_setup(scenario), guidance)
    return time.perf_counter() - start


def pinocchio_seconds(scenario: MotionSyncScenario) -> float:
    """Seconds spent inside the Pinocchio calls of one episode (the floor)."""
    spent = [0.0]
    originals = {name: getattr(pin, name) for name in TIMED}

    def timed(function):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                spent[0] += time.perf_counter() - start
        return wrapper

    try:
        for name, function in originals.items():
            setattr(pin, name, timed(function))
        episode(scenario)
    finally:
        for name, function in originals.items():
            setattr(pin, name, function)
    return spent[0]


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
    walls = [episode(scenario) for _ in range(args.repeats)]
    floors = [pinocchio_seconds(scenario) for _ in range(args.repeats)]
    wall = statistics.median(walls)
    floor = statistics.median(floors)
    print(f'machine: {describe()}')
    print(f'episode: {args.duration:.0f} s simulated, {ticks} control ticks at '
          f'{scenario.controller_rate_hz:.0f} Hz, median of {args.repeats} runs')
    print(f'wall time            {wall:8.3f} s   (min {min(walls):.3f}, max {max(walls):.3f})')
    print(f'real-time factor     {args.duration / wall:8.1f} x')
    print(f'per control tick     {wall / ticks * 1e6:8.1f} us')
    print(f'pinocchio floor      {floor / ticks * 1e6:8.1f} us per tick '
          f'({floor:.3f} s of the episode)')
    print(f'python overhead      {(wall - floor) / ticks * 1e6:8.1f} us per tick '
          f'({(wall - floor) / floor:.1f}x the floor)')


if __name__ == '__main__':
    main()
