"""Paper 002's training draw of joint failures: with a chance, one joint locked per episode.

Case (b) of the paper: a 50 % chance of a failure of any joint, locked from the start; case (c):
the same on joints 1, 5, 6, 7 only. ``latest`` > 0 also draws the failure time uniformly in
[0, latest] s (mid-episode failures, which the paper does not train on). ``observe`` gives the
policy the failed-joint one-hot (the paper's future work; ``build_observation``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from space_manipulator_dynamics.core.plant import JointLock
from spacegnc_util.core.validation import require, require_non_negative


@dataclass(frozen=True)
class FailureDraw:
    """:param chance: probability that an episode has a failure (paper 002: 0.5).
    :param joints: the joints a failure falls on, uniformly (1-based).
    :param latest: failure time drawn in [0, latest] s (0: from the start, as in the paper).
    :param observe: the policy's observation carries the failed-joint one-hot.
    """

    chance: float = 0.5
    joints: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7)
    latest: float = 0.0
    observe: bool = True

    def __post_init__(self) -> None:
        require(0.0 <= self.chance <= 1.0, 'failure.chance', f'must be in [0, 1], got '
                f'{self.chance!r}')
        require(len(self.joints) >= 1 and all(
            isinstance(j, int) and not isinstance(j, bool) and 1 <= j <= 7 for j in self.joints),
            'failure.joints', f'must list arm joints 1..7, got {list(self.joints)}')
        require_non_negative('failure.latest', self.latest)

    def draw(self, rng: np.random.Generator) -> tuple[JointLock, ...]:
        """No lock, or one, from ``rng`` (three draws whatever the outcome: streams stay
        aligned between episodes with and without a failure)."""
        happens, pick, when = rng.uniform(), rng.integers(len(self.joints)), rng.uniform()
        if happens >= self.chance:
            return ()
        return (JointLock(int(self.joints[pick]), float(when * self.latest)),)
