"""Episodes by seed: every episode's randomness from ``np.random.default_rng(seed)`` alone.

An episode draws its initial conditions (Table IV) and then its communication and observation
noise from its own generator, so it is the same episode alone or in any batch; batches only
vectorise the work (:func:`.eval_sim.simulate`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from .comm import CommConfig, EpisodeNoise, draw_episode_noise
from .config import N_AGENTS, TaskConfig
from .eval_sim import CAUSES, Controller, Outcome, simulate
from .initial import InitialState, sample_initial


def draw_episodes(seeds: Sequence[int], task: TaskConfig) -> tuple[InitialState, EpisodeNoise]:
    """Initial states and noise of the episodes ``seeds`` (one generator each)."""
    inits, noises = [], []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        inits.append(sample_initial(task, rng, 1))
        noises.append(draw_episode_noise(rng, task.steps))
    return InitialState.concatenate(inits), EpisodeNoise.stack(noises)


def evaluate(controller: Controller, seeds: Sequence[int], task: TaskConfig,
             comm: CommConfig, *, spin_deg: float | None = None, batch: int = 1000,
             stop_on_collision: bool = True) -> list[dict]:
    """One row per episode: seed, success, cause, min_distance, fuel_<i>, dock_time.

    :param spin_deg: a fixed target spin for every episode (deg/s); None: Table IV's range.
    """
    if spin_deg is not None:
        task = replace(task, spin_deg=spin_deg, spin_range_deg=0.0)
    rows: list[dict] = []
    for start in range(0, len(seeds), batch):
        chunk = seeds[start:start + batch]
        init, noise = draw_episodes(chunk, task)
        rows += outcome_rows(chunk, simulate(controller, init, noise, task, comm,
                                             stop_on_collision=stop_on_collision))
    return rows


def outcome_rows(seeds: Sequence[int], outcome: Outcome) -> list[dict]:
    """:class:`.eval_sim.Outcome` as plain rows."""
    rows = []
    for n, seed in enumerate(seeds):
        row = {'seed': int(seed), 'success': bool(outcome.success[n]),
               'cause': CAUSES[int(outcome.cause[n])],
               'min_distance': float(outcome.min_distance[n]),
               'inter_collision': bool(outcome.inter_collision[n]),
               'dock_time': float(outcome.dock_time[n])}
        row.update({f'fuel_{i}': float(outcome.fuel[n, i]) for i in range(N_AGENTS)})
        rows.append(row)
    return rows

