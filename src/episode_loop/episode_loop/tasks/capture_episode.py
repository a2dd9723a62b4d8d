"""One capture episode (paper 003) in process: the episode loop plus the coal distances.

:class:`CaptureSim` is the shared :class:`~episode_loop.core.loop.EpisodeSim` (the same plant,
target, controller and rate integration as every task) that also measures every monitored
pair's signed distance at every monitor sample (100 Hz in the capture scenarios: every control
tick) from the true states. :func:`run_capture` closes it with a guidance law until capture
(the ee within the capture radius: the episode ends there, as in the paper) or the time limit,
and scores eq. (12) of paper 003 per agent step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from space_manipulator_dynamics.core.collision import Distances

from ..core.loop import EpisodeSim
from ..core.nav_state import NavState
from ..core.pose_errors import PoseErrors
from .capture import CaptureScenario, collision_scene, episode_setup

Guidance = Callable[[NavState], NDArray[np.float64]]

#: Table 4's reward weights: C1 (per m of ee distance), C2 (per colliding pair), C3 (per rad/s).
C1, C2, C3 = -10.0, 100.0, 0.1


def step_reward(distance: float, rates: NDArray[np.float64], colliding_pairs: int) -> float:
    """Eq. (12): ``r = C1 d - C3 sum|rate_j| - C2 p`` with ``p`` the number of pairs in contact
    (the text: "for each instance that the manipulator intersects one of the obstacles")."""
    return C1 * distance - C3 * float(np.abs(rates).sum()) - C2 * colliding_pairs


class CaptureSim(EpisodeSim):
    """The episode loop with the capture scenario's collision scene measured at every sample."""

    def __init__(self, scenario: CaptureScenario) -> None:
        self.scene = collision_scene(scenario)
        self.distances = None
        #: the distances of every sample since the caller last cleared it, in order
        self.sampled: list[Distances] = []
        super().__init__(episode_setup(scenario))
        self.measure()

    def measure(self) -> Distances:
        """The true distances now (also kept as :attr:`distances`)."""
        self.distances = self.scene.update(self.plant.state[0], self.target.pose)
        return self.distances

    def _errors(self, goal: pin.SE3) -> PoseErrors:
        if self.distances is not None:           # not during the base class's __init__
            self.sampled.append(self.measure())
        return super()._errors(goal)


@dataclass(frozen=True)
class CaptureResult:
    """One capture episode.

    :param captured: the ee came within the capture radius.
    :param capture_time: s (nan when not captured).
    :param collided: some pair had a negative distance at some sample up to the end.
    :param collision_samples: samples (100 Hz) with any pair in contact.
    :param min_distance: the smallest signed distance over all pairs and samples, m.
    :param closest_pair: ``link-other`` where it occurred.
    :param final_distance: ee to grasp point at the end, m.
    :param episode_return: eq. (12) summed over the agent steps.
    :param steps: agent steps taken.
    :param rate_use: mean over steps of max_j |rate_j| / limit (1 = at the limit).
    :param t: (k,) sample times, s.  :param ee_distance: (k,) m.  :param clearance: (k,) m.
    """

    captured: bool
    capture_time: float
    collided: bool
    collision_samples: int
    min_distance: float
    closest_pair: str
    final_distance: float
    episode_return: float
    steps: int
    rate_use: float
    t: NDArray[np.float64]
    ee_distance: NDArray[np.float64]
    clearance: NDArray[np.float64]


def run_capture(scenario: CaptureScenario, guidance: Guidance) -> CaptureResult:
    """Run ``guidance`` on ``scenario`` to capture or the time limit (200 steps of 0.1 s)."""
    sim = CaptureSim(scenario)
    limit = scenario.joint_rate_limit
    times, ee_distance, clearance = [], [], []
    min_distance, closest = np.inf, ''
    collision_samples, episode_return, rate_use, steps = 0, 0.0, 0.0, 0
    capture_time = np.nan
    while not sim.done and np.isnan(capture_time):
        rates = np.clip(guidance(sim.nav_state()), -limit, limit)
        sim.sampled.clear()
        series = sim.step(rates)
        steps += 1
        rate_use += float(np.abs(rates).max()) / limit
        for (t, errors), distances in zip(series, sim.sampled, strict=True):
            times.append(t)
            ee_distance.append(errors.position)
            clearance.append(float(distances.distance.min()))
            k = distances.closest
            if distances.distance[k] < min_distance:
                min_distance = float(distances.distance[k])
                closest = '-'.join(sim.scene.pairs[k])
            collision_samples += int(distances.collision)
            if errors.position < scenario.capture_radius:
                capture_time = t
                break
        last = sim.distances
        episode_return += step_reward(ee_distance[-1], rates, int(np.sum(last.distance < 0.0)))
    return CaptureResult(
        captured=not np.isnan(capture_time), capture_time=float(capture_time),
        collided=collision_samples > 0, collision_samples=collision_samples,
        min_distance=min_distance, closest_pair=closest, final_distance=ee_distance[-1],
        episode_return=episode_return, steps=steps, rate_use=rate_use / max(steps, 1),
        t=np.array(times), ee_distance=np.array(ee_distance), clearance=np.array(clearance))
