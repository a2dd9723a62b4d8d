"""One docking episode as the ROS graph runs it: every node rebuilds it from the same file.

The plant, the comm link and the guidance nodes each read the ``docking`` section of the
episode file and draw the episode from ``np.random.default_rng(seed)`` exactly as
:func:`.evaluation.evaluate` does (initial state, then link and observation noise), so the
graph and the in-process evaluation run the same episode.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .comm import CommConfig, EpisodeNoise
from .config import TaskConfig
from .evaluation import draw_episodes
from .initial import InitialState


@dataclass(frozen=True)
class DockingEpisode:
    """:param seed: the episode's seed; :param spawn_key: with it, the episode's generator is
    ``default_rng(SeedSequence(seed, spawn_key))`` (a campaign run's stream; ``()``: the
    ``default_rng(seed)`` of :func:`.evaluation.evaluate`). :param guidance: ``mappo`` (shipped
    actors), ``lqr`` or a folder of ``actor_<i>.pt``. :param stop_on_collision,
    heard_filter: see :func:`.eval_sim.simulate`. :param shield: the actors' collision shield
    (:mod:`.shield`)."""

    seed: int = 0
    spawn_key: tuple[int, ...] = ()
    guidance: str = 'mappo'
    task: TaskConfig = field(default_factory=TaskConfig)
    comm: CommConfig = field(default_factory=CommConfig)
    stop_on_collision: bool = True
    heard_filter: bool = True
    shield: bool = True

    def draws(self) -> tuple[InitialState, EpisodeNoise]:
        rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=self.spawn_key))
        return draw_episodes([rng], self.task)


@dataclass(frozen=True)
class DockingEpisodeFile:
    """The episode file: one ``docking`` section all nodes read."""

    docking: DockingEpisode = field(default_factory=DockingEpisode)
