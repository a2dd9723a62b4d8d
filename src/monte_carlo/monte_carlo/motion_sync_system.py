"""The ``motion_sync`` campaign system: paper 000's episode, in process or as the ROS graph.

A run's scenario is, in order: the file's ``fixed`` values (any :class:`MotionSyncScenario`
field, nested), paper 000's draw (the task's ``sample`` with the file's ``randomisation``, unless
it is null) from generator 1 of the run, and then the fixed and sampled values written
over that draw, so a value the file names always wins. Joint failures (paper 002) are this
system with a ``locks`` entry. Both backends run the same :class:`EpisodeSetup`, so in lockstep
they give the same row.
"""

from __future__ import annotations

import math
import shutil
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from drl_guidance.core.selection import build_guidance, select_guidance
from episode_loop.core.episode_setup import EpisodeSetup, GuidanceSetup
from episode_loop.core.run import run_episode
from episode_loop.core.task import Task
from episode_loop.core.verdict import Verdict
from episode_loop.graph import EpisodeGraph, remove_recorded_shm
from episode_loop.tasks.motion_sync import TASK, MotionSyncScenario, Randomisation
from spacegnc_util.core.dataclass_io import from_dict, to_dict
from spacegnc_util.core.validation import require

from .core.scenario_file import CampaignSpec, RunSpec, merge

#: Sample rate of the error series kept for the envelope figure, Hz.
SERIES_RATE_HZ = 1.0

#: The longest episode a campaign or ``spacegnc episode``/``launch`` runs, s: a simulated day
#: (paper 000's episodes are 420 s); beyond it a run would not end in any useful time.
MAX_DURATION_S = 86_400.0


def check_duration(duration: float, name: str = 'duration') -> None:
    """A ValueError naming ``name`` unless ``duration`` is at most :data:`MAX_DURATION_S`."""
    require(duration <= MAX_DURATION_S, name,
            f'must be <= {MAX_DURATION_S:g} s (a simulated day), got {duration:g}')


def scenario_of(spec: RunSpec, task: Task = TASK) -> MotionSyncScenario:
    """The run's scenario (see the module docstring)."""
    return build_scenario(spec.campaign, spec.parameters(), spec.rng(1), task)


def build_scenario(campaign: CampaignSpec, parameters: Mapping[str, Any],
                   rng: np.random.Generator, task: Task = TASK) -> MotionSyncScenario:
    """``task``'s scenario of a run: fixed values, the task's draw, fixed values again."""
    scenario_type = task.scenario_type
    base = from_dict(scenario_type, dict(parameters), 'scenario')
    check_duration(base.duration, 'scenario.duration')
    if campaign.randomisation is None:
        return base
    drawn = task.sample(rng, randomisation(campaign, task), base)
    return from_dict(scenario_type, merge(to_dict(drawn), _dotted(parameters)), 'scenario')


def check_runnable(scenario: MotionSyncScenario, task: Task = TASK) -> EpisodeSetup:
    """The scenario's setup, once its plant builds (a lock on a joint the arm lacks, a state
    that does not fit the model): what a run would find only when it starts."""
    setup = task.setup(scenario)
    setup.plant.build()
    return setup


def randomisation(campaign: CampaignSpec, task: Task = TASK) -> Randomisation:
    """The file's ``randomisation`` section, checked: ranges low <= high, sizes >= 0."""
    rnd = from_dict(task.randomisation_type, dict(campaign.randomisation or {}),
                    'randomisation')
    for f in fields(rnd):
        value = getattr(rnd, f.name)
        if isinstance(value, tuple):
            require(value[0] <= value[1], f'randomisation.{f.name}',
                    f'low must be <= high, got {list(value)}')
        elif value is not None:
            require(value >= 0.0, f'randomisation.{f.name}', f'must be >= 0, got {value}')
    if getattr(rnd, 'target_radius', None) is not None:
        require(rnd.target_radius[0] > 0.0, 'randomisation.target_radius',
                f'radii must be > 0, got {list(rnd.target_radius)}')
    return rnd


def _dotted(parameters: Mapping[str, Any], prefix: str = '') -> dict[str, Any]:
    """Nested mapping -> ``{'a.b': value}`` (lists are values)."""
    flat = {}
    for key, value in parameters.items():
        if isinstance(value, Mapping):
            flat.update(_dotted(value, f'{prefix}{key}.'))
        else:
            flat[f'{prefix}{key}'] = value
    return flat


def guidance_setup(setup: GuidanceSetup, guidance: str) -> GuidanceSetup:
    """The file's ``guidance`` (classical, ppo or a policy file) applied to ``setup``; a policy
    is loaded here once, so a bad file is a bad scenario."""
    try:
        return select_guidance(setup, guidance)
    except (OSError, RuntimeError, ValueError) as exc:
        raise ValueError(f'guidance: cannot use {guidance!r}: {exc}') from None


def run_setup(spec: RunSpec, scenario: MotionSyncScenario, task: Task = TASK) -> EpisodeSetup:
    setup = task.setup(scenario)
    return replace(setup, guidance=guidance_setup(setup.guidance, spec.campaign.guidance))


class MotionSyncSystem:
    """Paper 000's motion synchronisation (and paper 002's joint failures, with ``locks``)."""

    name = 'motion_sync'
    task: Task = TASK
    parameters = ('omega_trg_deg', 'omega_err_deg', 'target_radius', 'grasp_radius',
                  'base_offset', 'joint_offset_deg', 'locked_joint', 'lock_time', 'grasp_y',
                  'grasp_z')
    columns = (*parameters, 'first_entry', 'longest_inside', 'final_along', 'final_across',
               'final_attitude_deg', 'min_singular_value', 'min_clearance', 'closest_pair',
               'duration')
    #: The parameters as the papers name them, with their units (report axes and headings).
    labels = {'omega_trg_deg': r'target spin rate $\omega_{trg}$ [deg/s]',
              'omega_err_deg': r'spin-rate error $\omega_{err}$ [deg/s]',
              'target_radius': 'target radius [m]',
              'grasp_radius': 'grasp point from the face centre [m]',
              'base_offset': 'initial base offset [m]',
              'joint_offset_deg': 'largest initial joint offset [deg]',
              'locked_joint': 'locked joint'}
    backends = ('inproc', 'ros')
    batch_size = 1

    def validate(self, campaign: CampaignSpec) -> None:
        """Build the scenario with every distribution at each of its extremes."""
        task = self.task
        randomisation(campaign, task)
        rng = np.random.default_rng(0)
        setup = check_runnable(build_scenario(campaign, campaign.parameters({}), rng, task),
                               task)
        guidance_setup(setup.guidance, campaign.guidance)
        firsts = {name: d.extremes()[0] for name, d in campaign.distributions.items()}
        for name, distribution in campaign.distributions.items():
            for value in distribution.extremes():
                try:
                    check_runnable(build_scenario(
                        campaign, campaign.parameters({**firsts, name: value}), rng, task),
                        task)
                except ValueError as exc:
                    raise ValueError(f'distributions.{name} = {value!r}: {exc}') from None

    def run_figure(self, campaign: CampaignSpec, index: int, path: Path, title: str = ''
                   ) -> Verdict:
        """Re-run run ``index`` in process (the graph in lockstep is the same episode, to
        1e-9) and write its page of panels (:mod:`.run_figures`) to ``path``; its verdict."""
        from .core.scenario_file import run_spec
        from .run_figures import plot_run, simulate

        spec = run_spec(campaign, index)
        setup = run_setup(spec, scenario_of(spec, self.task), self.task)
        result, detail = simulate(setup, build_guidance(setup.guidance))
        plot_run(result, detail, setup, path, title)
        return result.verdict

    def run_batch(self, runs: Sequence[RunSpec]) -> Iterable[dict]:
        for spec in runs:
            scenario = scenario_of(spec, self.task)
            setup = run_setup(spec, scenario, self.task)
            if spec.run_dir:      # the resolved scenario: spacegnc episode/launch replay it
                fresh_run_dir(Path(spec.run_dir))
                (Path(spec.run_dir) / 'scenario.yaml').write_text(
                    yaml.safe_dump(to_dict(scenario), sort_keys=False))
            if spec.backend == 'ros':
                result = _graph_result(spec, setup, scenario)
            else:
                episode = run_episode(setup, build_guidance(setup.guidance))
                v = episode.verdict
                result = {'t': episode.t, 'along': episode.along, 'across': episode.across,
                          'attitude': episode.attitude, 'success': v.success,
                          'first_entry': v.first_entry, 'longest_inside': v.longest_inside,
                          'cause': v.cause, 'min_singular_value': episode.min_singular_value,
                          'min_clearance': episode.min_clearance,
                          'closest_pair': episode.closest_pair, **episode.extra}
            yield self.row(spec, scenario, result)

    def row(self, spec: RunSpec, scenario: MotionSyncScenario,
            result: Mapping[str, Any]) -> dict:
        """The results row of one run (``result``: the episode's series and verdict)."""
        return _row(spec, scenario, result)


def fresh_run_dir(run_dir: Path) -> None:
    """An empty ``run_dir``: what an attempt that left no row wrote there (its worker killed,
    or the campaign, before ``--resume``) goes, so that nothing of it is trusted or in the way
    (a bag directory is never written over), and so do the shared-memory segments its graph's
    nodes, killed with their worker, left in /dev/shm."""
    if run_dir.exists():
        remove_recorded_shm(run_dir)
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)


def _graph_result(spec: RunSpec, setup: EpisodeSetup, scenario: MotionSyncScenario) -> dict:
    """The run as the ROS graph on its own domain; a run without a verdict is a failure."""
    run_dir = Path(spec.run_dir)
    graph = EpisodeGraph(setup, run_dir, domain_id=spec.domain_id,
                         record=run_dir / 'bag' if spec.record else None)
    outcome = graph.run(timeout=60.0 + 4.0 * scenario.duration)
    if outcome.result is None:
        return {'success': False, 'cause': outcome.cause}
    return outcome.result


def _row(spec: RunSpec, scenario: MotionSyncScenario, result: Mapping[str, Any]) -> dict:
    row = {
        'run': spec.index, 'success': bool(result['success']), 'cause': result['cause'],
        'omega_trg_deg': scenario.omega_trg_deg, 'omega_err_deg': scenario.omega_err_deg,
        'target_radius': scenario.target.radius,
        'grasp_radius': float(np.hypot(*scenario.grasp_point)),
        'base_offset': float(np.linalg.norm(scenario.base_offset)),
        'joint_offset_deg': float(np.abs(scenario.joint_offsets_deg).max()),
        'locked_joint': ' '.join(str(lock.joint) for lock in scenario.locks),
        'lock_time': ' '.join(f'{lock.time:g}' for lock in scenario.locks),
        'grasp_y': scenario.grasp_point[0], 'grasp_z': scenario.grasp_point[1],
        'duration': scenario.duration,
        # the arm's smallest clearance to the target and its base (none from a lost graph)
        'min_clearance': result.get('min_clearance', math.nan),
        'closest_pair': result.get('closest_pair', ''),
    }
    return {**row, **result_columns(result, scenario.monitor_rate_hz)}


def result_columns(result: Mapping[str, Any], monitor_rate_hz: float) -> dict:
    """The verdict's and the error series' columns of a row, and the series kept for the
    envelope figure (none for a run without a series: a graph that gave no verdict)."""
    row: dict[str, Any] = {}
    if 't' not in result:
        return row
    t = np.asarray(result['t'])
    errors = {key: np.asarray(result[key]) for key in ('along', 'across', 'attitude')}
    row.update(first_entry=result['first_entry'], longest_inside=result['longest_inside'],
               min_singular_value=result['min_singular_value'],
               final_along=float(errors['along'][-1]), final_across=float(errors['across'][-1]),
               final_attitude_deg=math.degrees(errors['attitude'][-1]))
    step = max(1, round(monitor_rate_hz / SERIES_RATE_HZ))
    row['series'] = {'t': t[step - 1::step],
                     **{key: value[step - 1::step] for key, value in errors.items()}}
    return row


SYSTEM = MotionSyncSystem()
