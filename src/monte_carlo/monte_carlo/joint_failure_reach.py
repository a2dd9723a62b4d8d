"""Paper 002's reachability check: is each campaign episode's goal reachable with its joint locked?

For every run of a ``joint_failure`` campaign (the same scenarios, from the same seeds, as
``spacegnc mc joint_failure``), the goal at t = 0 with the base at its station (the
free-flying base holds it; the goal is still in the base frame for a synchronised base) and
the locked joint at its initial angle: inverse kinematics over the six other joints
(:func:`space_manipulator_dynamics.core.reach.reach`), judged with the task's own errors and
thresholds (5 cm along and across, 5 deg). Kinematics only (no collisions): an upper bound.

    python -m monte_carlo.joint_failure_reach --joint 3 --runs 10 --seed 2026 \\
        --out results/joint_failure/reach/joint_3.csv
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import TASK, MotionSyncScenario
from space_manipulator_dynamics.core.reach import reach

from .campaign import load_campaign
from .core.scenario_file import run_spec
from .motion_sync_system import scenario_of

FIELDS = ('run', 'seed', 'locked_joint', 'reachable', 'along', 'across', 'attitude_deg')


def goal_reachable(scenario: MotionSyncScenario, rng: np.random.Generator,
                   restarts: int = 8) -> tuple[bool, tuple[float, float, float]]:
    """Whether the free joints can put the ee inside the thresholds at the t = 0 goal, with
    the base at its station; and the best errors ``(along, across, attitude)``."""
    at_station = EpisodeSim(TASK.setup(replace(scenario, base_offset=(0.0, 0.0, 0.0))))
    servicer = at_station.plant.servicer
    q = at_station.plant.q
    goal = at_station.goal()
    best = reach(servicer, q, [lock.joint for lock in scenario.locks], goal, rng, restarts)
    errors = TASK.errors(pin.Quaternion(q[3:7]).toRotationMatrix(), best.ee, goal)
    return (scenario.thresholds.inside(errors),
            (errors.along, errors.across, errors.attitude))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m monte_carlo.joint_failure_reach',
                                     description=__doc__.splitlines()[0])
    parser.add_argument('--joint', type=int, required=True, help='the locked joint, 1..7')
    parser.add_argument('--runs', type=int, default=10)
    parser.add_argument('--seed', type=int, default=2026, help='the campaign seed')
    parser.add_argument('--restarts', type=int, default=8, help='random IK starts per run')
    parser.add_argument('--out', type=Path, required=True, help='CSV of one row per run')
    args = parser.parse_args(argv)
    try:
        campaign = load_campaign('joint_failure', seed=args.seed,
                                 values={'locks': [{'joint': args.joint}]})
    except ValueError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    reachable = 0
    with args.out.open('w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(FIELDS)
        for index in range(args.runs):
            spec = run_spec(campaign, index)
            ok, (along, across, attitude) = goal_reachable(scenario_of(spec), spec.rng(9),
                                                           args.restarts)
            reachable += ok
            writer.writerow((index, spec.seed, args.joint, ok, along, across,
                             math.degrees(attitude)))
    print(f'joint {args.joint}: goal reachable in {reachable}/{args.runs} runs ({args.out})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
