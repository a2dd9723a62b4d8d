"""The task plug-in: what one of the papers' problems gives the episode loop.

The loop (:mod:`episode_loop.core.loop`) owns the blocks and their rates: plant, target and
navigation, the controller at 100 Hz, guidance at its period, the monitor's samples. A task
owns what makes one problem differ from another:

- its scenario (a frozen dataclass: every number of one episode, validated, the YAML a user
  writes) and the randomisation campaigns and training draw it from;
- :meth:`Task.setup`: the scenario resolved into the episode's sections (initial conditions,
  payload, joint locks, goal, thresholds) — the episode file the graph's nodes read;
- :meth:`Task.errors`: the errors judged against its thresholds, from the true states.

Tasks are found by name (:func:`episode_loop.tasks.get_task`) so that the monitor node, which
reads only its section of the episode file, judges with the same errors as the in-process loop.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .episode_setup import EpisodeSetup
from .pose_errors import PoseErrors


class Task(Protocol):
    """One problem of the papers on the shared episode loop (see the module docstring)."""

    name: str
    scenario_type: type          # the scenario dataclass
    randomisation_type: type     # the ranges it is drawn from

    def sample(self, rng: np.random.Generator, randomisation: Any = None,
               base: Any = None) -> Any:
        """One episode's scenario drawn from ``rng`` around ``base``."""

    def setup(self, scenario: Any) -> EpisodeSetup:
        """The scenario resolved into every block's section."""

    def errors(self, base_rotation: NDArray[np.float64], ee: pin.SE3,
               goal: pin.SE3) -> PoseErrors:
        """The judged errors from the true base attitude, ee pose and goal (world).

        A plant with a ball-jointed payload also passes ``payload_rotation=`` (its ``eeRp``);
        a task that judges the held body accepts it. The first four fields are
        :class:`PoseErrors`'; any further ones are extra columns of the series.
        """
