"""The papers' success verdict from a sampled error series.

Paper 001 section 4.1: an episode succeeds when the end effector stays inside the thresholds
*continuously* for at least ``hold_time`` (30 s), not merely when it first enters them. Each sample
stands for the interval up to the next one, so ``k`` consecutive inside samples at period ``dt``
count as ``k dt`` seconds inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class Verdict:
    """Outcome of one episode.

    :param success: inside for ``hold_time`` continuously (a later singular stop keeps it).
    :param first_entry: time of the first inside sample, s (NaN if never inside).
    :param longest_inside: longest continuous time inside, s.
    :param cause: ``''`` on success, else ``singular``, ``never_inside`` or ``not_held``.
    """

    success: bool
    first_entry: float
    longest_inside: float
    cause: str


def evaluate(times: ArrayLike, inside: ArrayLike, dt: float, hold_time: float,
             singular: bool = False) -> Verdict:
    """Verdict from sample ``times`` (s) and boolean ``inside`` flags sampled every ``dt``."""
    times = np.asarray(times, dtype=float)
    inside = np.asarray(inside, dtype=bool)
    if not inside.any():
        return Verdict(False, float('nan'), 0.0, 'singular' if singular else 'never_inside')
    # Run lengths of consecutive True samples: diff of the padded flags marks starts and ends.
    edges = np.diff(np.concatenate(([0], inside.astype(np.int8), [0])))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    longest = float((ends - starts).max() * dt)
    held = longest >= hold_time - 1e-9
    if held:
        cause = ''
    else:
        cause = 'singular' if singular else 'not_held'
    return Verdict(held, float(times[starts[0]]), longest, cause)
