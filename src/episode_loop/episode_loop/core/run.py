"""The in-process episode: a guidance law closing the episode loop (:class:`EpisodeSim`).

No ROS: this is what training, campaigns and the ROS graph's parity test compare against.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .clearance import NOT_MEASURED, ClearanceMonitor
from .episode_setup import EpisodeSetup
from .loop import EpisodeSim
from .nav_state import NavState
from .verdict import Verdict, evaluate

Guidance = Callable[[NavState], NDArray[np.float64]]


@dataclass(frozen=True)
class EpisodeResult:
    """Time series (one sample per monitor period) and the verdict of one episode.

    :param t: (k,) s.  :param along: (k,) m.  :param across: (k,) m.  :param attitude: (k,) rad.
    :param min_singular_value: smallest GJM singular value seen at the guidance steps.
    :param verdict: the papers' success verdict.
    :param stopped_singular: the episode stopped early on a singular configuration.
    :param extra: the task's extra error columns by name, (k,) each (e.g. paper 001's
        ``ee_attitude`` and ``joint_angle``).
    :param min_clearance: the arm's smallest clearance to the target and its base at the
        guidance steps, m (< 0: contact; inf when the task measures none).
    :param closest_pair: the pair that had it (``link7-body``).
    """

    t: NDArray[np.float64]
    along: NDArray[np.float64]
    across: NDArray[np.float64]
    attitude: NDArray[np.float64]
    min_singular_value: float
    verdict: Verdict
    stopped_singular: bool
    extra: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    min_clearance: float = float('inf')
    closest_pair: str = ''


def run_episode(setup: EpisodeSetup, guidance: Guidance,
                observe: Callable[[EpisodeSim, float], None] | None = None) -> EpisodeResult:
    """Run one episode to its time limit or to a singular configuration.

    :param observe: called with the simulation and its smallest GJM singular value at the
        start and after every guidance step (reports record the states it reads; it must not
        change them).
    """
    sim = EpisodeSim(setup)
    monitor = setup.monitor
    clearance = ClearanceMonitor(monitor.servicer, monitor.shape) if monitor.clearance else None
    samples = []
    min_sv = sim.smallest_singular_value()
    singular = min_sv < monitor.min_singular_value
    if clearance is not None:
        clearance.check(sim.plant.q, sim.goal())
    if observe is not None:
        observe(sim, min_sv)
    while not sim.done and not singular:
        samples.extend(sim.step(guidance(sim.nav_state())))
        sigma = sim.smallest_singular_value()
        min_sv = min(min_sv, sigma)
        singular = sigma < monitor.min_singular_value
        if clearance is not None:
            clearance.check(sim.plant.q, sim.goal())
        if observe is not None:
            observe(sim, sigma)
    t = np.array([s[0] for s in samples])
    names = type(samples[0][1])._fields if samples else ()
    errors = np.array([tuple(s[1]) for s in samples]).reshape(-1, max(len(names), 4))
    inside = [monitor.thresholds.inside(s[1]) for s in samples]
    verdict = evaluate(t, inside, monitor.period, monitor.thresholds.hold_time, singular)
    extra = {name: errors[:, i] for i, name in enumerate(names[4:], 4)}
    smallest = clearance.smallest if clearance is not None else NOT_MEASURED
    return EpisodeResult(t, errors[:, 0], errors[:, 1], errors[:, 2], min_sv, verdict, singular,
                         extra, smallest.distance, smallest.pair)
