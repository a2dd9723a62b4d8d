"""Cost of the safety filter per guidance step (issue 15 goal: <= 1 ms).

States are recorded from real episodes, then each guidance step is timed alone, as medians over
``--repeats`` passes. ``--task capture``: paper 003's non-cooperative case and its randomised
draws, the resolved-rate law without repulsion, so the filter meets active constraints (3 arm
joints, 9 pairs). ``--task servicer``: the 7-DOF servicer against the tumbling target's body and
panels and its base (7 joints, 27 pairs), paper 000's randomisation with the goal on the face
(standoff 0), the classical law, so the filter holds the ee off it. Timed:

- the floor: the coal distances of every pair (``CollisionScene.update``), which any
  collision-aware guidance pays;
- the filter's geometry (distances, witness-point Jacobians, the target's drift: the
  :class:`ClearanceGeometry` read the law and the filter share);
- the filter's QP alone (proxsuite's dense ProxQP, warm-started), and the whole filter step
  (geometry + QP), with the ratios to the floor.

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/safety_filter.py
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

import numpy as np
from drl_guidance.core.capture import CaptureGeometry, ResolvedRateConfig, ResolvedRateGuidance
from drl_guidance.core.pair_rates import ClearanceGeometry, target_clearance
from drl_guidance.core.safety_filter import SafetyFilter, SafetyFilterConfig
from drl_guidance.core.selection import build_guidance
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.nav_state import NavState
from episode_loop.tasks import capture, motion_sync
from episode_loop.tasks.capture_episode import CaptureSim
from machine import describe

#: (the filter of one episode, a nav state of it) for every guidance step recorded.
States = list[tuple[SafetyFilter, NavState]]


def capture_states(episodes: int) -> tuple[States, np.ndarray]:
    """The capture steps of ``episodes`` episodes, and the command filtered at each."""
    case = capture.paper_case('noncooperative_flying')
    rng = np.random.default_rng(15)
    states = []
    for i in range(episodes):
        scenario = case if i == 0 else capture.sample_scenario(rng, None, case)
        sim = CaptureSim(scenario)
        law = ResolvedRateGuidance(scenario, replace(ResolvedRateConfig(), repulsion=0.0))
        safety = SafetyFilter(CaptureGeometry(scenario))
        while not sim.done:
            nav = sim.nav_state()
            states.append((safety, nav))
            sim.step(law(nav))
    return states, np.array([0.5, -0.5, 0.5])


def servicer_states(episodes: int, steps: int = 200) -> tuple[States, np.ndarray]:
    """The first ``steps`` guidance steps of ``episodes`` motion-synchronisation episodes with
    the goal on the target's face, and the command filtered at each."""
    rng = np.random.default_rng(15)
    states = []
    for _ in range(episodes):
        scenario = replace(motion_sync.sample_scenario(rng), standoff=0.0)
        setup = motion_sync.episode_setup(scenario)
        sim = EpisodeSim(setup)
        law = build_guidance(setup.guidance)
        safety = SafetyFilter(target_clearance(setup.guidance), SafetyFilterConfig(
            rate_limit=law.config.max_joint_rate))
        for _ in range(steps):
            nav = sim.nav_state()
            states.append((safety, nav))
            sim.step(safety(nav, law(nav)))
    return states, np.full(7, 0.06)


def median_us(samples: list[float]) -> float:
    return 1e6 * statistics.median(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--task', choices=('capture', 'servicer'), default='capture')
    parser.add_argument('--episodes', type=int, default=5)
    parser.add_argument('--repeats', type=int, default=3)
    args = parser.parse_args()
    print(describe())
    states, command = (capture_states if args.task == 'capture'
                       else servicer_states)(args.episodes)
    floor, geom, qp, whole = [], [], [], []
    for _ in range(args.repeats):
        for safety, nav in states:
            geometry: ClearanceGeometry = safety.geometry
            start = time.perf_counter()
            geometry.scene.update(nav.q, geometry.target_pose(nav))
            floor.append(time.perf_counter() - start)
            geometry.forget()                     # time the read, not the cache
            start = time.perf_counter()
            geometry.at(nav)
            geom.append(time.perf_counter() - start)
            start = time.perf_counter()
            safety(nav, command)                  # geometry cached: the QP and its set-up
            qp.append(time.perf_counter() - start)
            geometry.forget()
            start = time.perf_counter()
            safety(nav, command)
            whole.append(time.perf_counter() - start)
    filters = {id(safety): safety for safety, _ in states}.values()
    changed = sum(f.stats.changed for f in filters)
    steps = sum(f.stats.steps for f in filters)
    slack = sum(f.stats.infeasible for f in filters)
    pairs = len(states[0][0].geometry.scene.pairs)
    print(f'{args.task}: {len(states)} guidance steps x {args.repeats}; the filter changed '
          f'{changed}/{steps} commands, slack used in {slack}')
    print(f'floor (coal distances, {pairs} pairs): {median_us(floor):.1f} us')
    print(f'geometry (distances + Jacobians + drift): {median_us(geom):.1f} us '
          f'({statistics.median(geom) / statistics.median(floor):.2f}x floor)')
    print(f'QP alone (proxsuite dense, warm start): {median_us(qp):.1f} us '
          f'({statistics.median(qp) / statistics.median(floor):.2f}x floor)')
    print(f'filter step (geometry + QP): {median_us(whole):.1f} us '
          f'({statistics.median(whole) / statistics.median(floor):.2f}x floor); '
          f'goal <= 1000 us: {"met" if statistics.median(whole) <= 1e-3 else "NOT met"}; '
          f'95th percentile {1e6 * float(np.percentile(whole, 95)):.1f} us')


if __name__ == '__main__':
    main()
