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


def draw_episodes(rngs: Sequence[np.random.Generator], task: TaskConfig
                  ) -> tuple[InitialState, EpisodeNoise]:
    """Initial states and noise of one episode per generator."""
    inits, noises = [], []
    for rng in rngs:
        inits.append(sample_initial(task, rng, 1))
        noises.append(draw_episode_noise(rng, task.steps))
    return InitialState.concatenate(inits), EpisodeNoise.stack(noises)


def run_episodes(controller: Controller, rngs: Sequence[np.random.Generator], task: TaskConfig,
                 comm: CommConfig, *, batch: int = 1000, stop_on_collision: bool = True,
                 heard_filter: bool = True) -> list[dict]:
    """One row per generator, in order (see :func:`outcome_rows`), ``batch`` at a time
    (``stop_on_collision``, ``heard_filter``: see :func:`.eval_sim.simulate`)."""
    rows: list[dict] = []
    for start in range(0, len(rngs), batch):
        init, noise = draw_episodes(rngs[start:start + batch], task)
        rows += outcome_rows(simulate(controller, init, noise, task, comm,
                                      stop_on_collision=stop_on_collision,
                                      heard_filter=heard_filter))
    return rows


def evaluate(controller: Controller, seeds: Sequence[int], task: TaskConfig,
             comm: CommConfig, *, spin_deg: float | None = None, batch: int = 1000,
             stop_on_collision: bool = True, heard_filter: bool = True) -> list[dict]:
    """Rows of the episodes ``np.random.default_rng(seed)``, with their ``seed``.

    :param spin_deg: a fixed target spin for every episode (deg/s); None: Table IV's range.
    """
    if spin_deg is not None:
        task = replace(task, spin_deg=spin_deg, spin_range_deg=0.0)
    rows = run_episodes(controller, [np.random.default_rng(s) for s in seeds], task, comm,
                        batch=batch, stop_on_collision=stop_on_collision,
                        heard_filter=heard_filter)
    return [{'seed': int(seed), **row} for seed, row in zip(seeds, rows, strict=True)]


def outcome_rows(outcome: Outcome) -> list[dict]:
    """:class:`.eval_sim.Outcome` as plain rows: success, cause ('' on success),
    min_distance (m), inter_collision, dock_time (s, nan unless all docked), fuel_<i> (N s)."""
    rows = []
    for n in range(len(outcome.success)):
        row = {'success': bool(outcome.success[n]),
               'cause': CAUSES[int(outcome.cause[n])],
               'min_distance': float(outcome.min_distance[n]),
               'inter_collision': bool(outcome.inter_collision[n]),
               'dock_time': float(outcome.dock_time[n])}
        row.update({f'fuel_{i}': float(outcome.fuel[n, i]) for i in range(N_AGENTS)})
        rows.append(row)
    return rows

