"""The ``capture`` campaign system: paper 003's collision-free capture, in process.

A run's scenario is the file's ``fixed`` values (and sampled ``distributions``): one of paper
003's cases, as the shipped ``capture_*.yaml`` write it; with a ``randomisation`` section (not
null) the task's draw (:func:`episode_loop.tasks.capture.sample_scenario`) is made *around*
that case from generator 1 of the run (unlike motion_sync's, whose fixed values win over its
draw: here the fixed values are the centre of the draw).

Guidance (the file's ``guidance`` or ``--guidance``):

* ``resolved_rate``: the classical law with its repulsive term on the coal distances;
* ``direct``: the same law without the repulsive term (collision-blind);
* either with ``+filter``: behind the CBF safety filter (:mod:`drl_guidance.core.safety_filter`).

Success is a capture with no contact at any sample before it (paper 003: "collision-free paths
to the grasping locations"); ``reachable`` (:func:`~episode_loop.tasks.capture.reachable`) is
recorded per run, so that rates can be given against the reachable runs.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from drl_guidance.core.capture import CaptureGeometry, ResolvedRateConfig, ResolvedRateGuidance
from drl_guidance.core.safety_filter import FilteredGuidance, SafetyFilter, SafetyFilterConfig
from drl_guidance.core.selection import FILTER_SUFFIX
from episode_loop.tasks.capture import TASK, CaptureScenario, reachable
from episode_loop.tasks.capture_episode import CaptureResult, run_capture
from spacegnc_util.core.dataclass_io import from_dict
from spacegnc_util.core.validation import require

from .core.scenario_file import CampaignSpec, RunSpec
from .motion_sync_system import check_runnable, randomisation

#: Guidance names of a capture campaign.
LAWS = ('resolved_rate', 'direct')


def parse_guidance(name: str) -> tuple[str, bool]:
    """``(law, filtered)`` of a guidance name; a ValueError naming ``guidance`` otherwise."""
    law = name.removesuffix(FILTER_SUFFIX)
    require(law in LAWS, 'guidance', f'a capture campaign runs one of '
            f'{", ".join(LAWS)}, each optionally with {FILTER_SUFFIX}; got {name!r}')
    return law, name.endswith(FILTER_SUFFIX)


def build_capture_guidance(scenario: CaptureScenario, name: str):
    """The named guidance for one episode, and its filter (``None`` without one)."""
    law, filtered = parse_guidance(name)
    geometry = CaptureGeometry(scenario)
    no_repulsion = {} if law == 'resolved_rate' else {'repulsion': 0.0}
    config = ResolvedRateConfig(rate_limit=scenario.joint_rate_limit, **no_repulsion)
    guidance = ResolvedRateGuidance(scenario, config, geometry)
    if not filtered:
        return guidance, None
    safety = SafetyFilter(geometry, SafetyFilterConfig(rate_limit=scenario.joint_rate_limit))
    return FilteredGuidance(guidance, safety), safety


def outcome(result: CaptureResult) -> tuple[bool, str]:
    """``(success, cause)`` of a run: captured with no contact before; else ``collision``,
    ``timeout`` or both."""
    success = result.captured and not result.collided
    return success, '' if success else '+'.join(
        c for c, bad in (('collision', result.collided), ('timeout', not result.captured)) if bad)


def scenario_of(campaign: CampaignSpec, parameters: Mapping[str, Any],
                rng: np.random.Generator) -> CaptureScenario:
    """A run's scenario (see the module docstring)."""
    case = from_dict(CaptureScenario, dict(parameters), 'scenario')
    if campaign.randomisation is None:
        return case
    return TASK.sample(rng, randomisation(campaign, TASK), case)


class CaptureSystem:
    """Paper 003's four cases and their randomised versions."""

    name = 'capture'
    task = TASK
    parameters = ('speed', 'omega_deg', 'reachable')
    columns = (*parameters, 'captured', 'collided', 'capture_time', 'collision_samples',
               'min_distance', 'closest_pair', 'final_distance', 'episode_return', 'steps',
               'rate_use', 'filter_changed', 'filter_infeasible', 'filter_max_change')
    backends = ('inproc',)
    batch_size = 20

    def validate(self, campaign: CampaignSpec) -> None:
        parse_guidance(campaign.guidance)
        randomisation(campaign, TASK)
        check_runnable(scenario_of(campaign, campaign.parameters({}), np.random.default_rng(0)),
                       TASK)

    def run_batch(self, runs: Sequence[RunSpec]) -> Iterable[dict]:
        for spec in runs:
            scenario = scenario_of(spec.campaign, spec.parameters(), spec.rng(1))
            guidance, safety = build_capture_guidance(scenario, spec.campaign.guidance)
            result = run_capture(scenario, guidance)
            success, cause = outcome(result)
            stats = safety.stats if safety is not None else None
            speed = float(sum(v * v for v in scenario.target_velocity) ** 0.5)
            yield {
                'run': spec.index, 'success': success, 'cause': cause,
                'speed': speed, 'omega_deg': float(max(map(abs, scenario.target_omega_deg))),
                'reachable': reachable(scenario), 'captured': result.captured,
                'collided': result.collided, 'capture_time': result.capture_time,
                'collision_samples': result.collision_samples,
                'min_distance': result.min_distance, 'closest_pair': result.closest_pair,
                'final_distance': result.final_distance,
                'episode_return': result.episode_return, 'steps': result.steps,
                'rate_use': result.rate_use,
                'filter_changed': stats.changed if stats else 0,
                'filter_infeasible': stats.infeasible if stats else 0,
                'filter_max_change': stats.max_change if stats else 0.0,
            }


SYSTEM = CaptureSystem()
