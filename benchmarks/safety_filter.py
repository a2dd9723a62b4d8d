"""Cost of the capture safety filter per guidance step (issue 15 goal: <= 1 ms).

States are recorded from real episodes (paper 003's non-cooperative case and its randomised
draws, the resolved-rate law without repulsion, so the filter meets active constraints), then
each guidance step is timed alone, as medians over ``--repeats`` passes:

- the floor: the coal distances of every pair (``CollisionScene.update``), which any
  collision-aware guidance pays;
- the filter's geometry (distances, witness-point Jacobians, the target's drift: the
  :class:`CaptureGeometry` read the law and the filter share);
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
from drl_guidance.core.safety_filter import SafetyFilter
from episode_loop.tasks.capture import paper_case, sample_scenario
from episode_loop.tasks.capture_episode import CaptureSim
from machine import describe


def recorded_states(episodes: int) -> list[tuple[object, object]]:
    """(scenario, nav state) pairs of every guidance step of ``episodes`` episodes."""
    case = paper_case('noncooperative_flying')
    rng = np.random.default_rng(15)
    states = []
    for i in range(episodes):
        scenario = case if i == 0 else sample_scenario(rng, None, case)
        sim = CaptureSim(scenario)
        law = ResolvedRateGuidance(scenario, replace(ResolvedRateConfig(), repulsion=0.0))
        while not sim.done:
            nav = sim.nav_state()
            states.append((scenario, nav))
            sim.step(law(nav))
    return states


def median_us(samples: list[float]) -> float:
    return 1e6 * statistics.median(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--episodes', type=int, default=5)
    parser.add_argument('--repeats', type=int, default=3)
    args = parser.parse_args()
    print(describe())
    states = recorded_states(args.episodes)
    scenario = states[0][0]
    geometry = CaptureGeometry(scenario)
    safety = SafetyFilter(geometry)
    floor, geom, qp, whole = [], [], [], []
    command = np.array([0.5, -0.5, 0.5])
    for _ in range(args.repeats):
        for _, nav in states:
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
    stats = safety.stats
    print(f'{len(states)} guidance steps x {args.repeats}; the filter changed '
          f'{stats.changed}/{stats.steps} commands, slack used in {stats.infeasible}')
    print(f'floor (coal distances, {len(geometry.scene.pairs)} pairs): '
          f'{median_us(floor):.1f} us')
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
