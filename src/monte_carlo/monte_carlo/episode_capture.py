"""``spacegnc episode capture...``: one capture episode (paper 003) in process.

The scenario is a capture campaign's (a shipped ``capture_*`` name, ``capture`` for
``capture_cooperative_floating``, or a scenario file of system ``capture``, as
``episode.task_of`` tells them): its first run under ``--seed`` as the campaign seed, so the
deterministic Table 5 cases are the same episode for every seed and a ``_random`` one draws a new
episode per seed. ``--set`` fixes a field of the case
(``--set base_mode=free_flying``), ``--guidance`` replaces the file's (``resolved_rate``,
``direct``, either with ``+filter``). Writes ``capture.png`` (the ee's distance to the grasp point
and the smallest clearance against time) and ``capture.csv``; prints the verdict the campaign
would give the run (captured with no contact before it) and what the safety filter did.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

from episode_loop.tasks.capture import CaptureScenario, reachable
from episode_loop.tasks.capture_episode import CaptureResult, run_capture

from .campaign import load_campaign
from .campaign_command import assignment
from .capture_system import build_capture_guidance, outcome, scenario_of
from .core.scenario_file import run_spec
from .figures import plot_capture

#: The shipped campaign ``spacegnc episode capture`` runs: Table 5's cooperative target, the
#: base free floating.
DEFAULT_CASE = 'capture_cooperative_floating'


def is_capture_name(name: str) -> bool:
    """``capture`` or a shipped ``capture_*`` campaign's name (not a file)."""
    return name == 'capture' or (name.startswith('capture_') and not Path(name).suffix)


def capture_scenario(args: argparse.Namespace) -> tuple[CaptureScenario, str, str]:
    """The episode's scenario, its campaign's name and the guidance to run."""
    if args.omega_deg is not None:
        raise ValueError('omega_deg: a capture target spins about three axes: '
                         "--set 'target_omega_deg=[0.5, 1.0, 0.0]' (deg/s, target frame)")
    values = dict(assignment(text) for text in args.set)
    if args.duration is not None:
        values['duration'] = args.duration
    name = DEFAULT_CASE if args.scenario == 'capture' else args.scenario
    campaign = load_campaign(name, seed=args.seed, guidance=args.guidance, values=values)
    spec = run_spec(campaign, 0)
    return scenario_of(campaign, spec.parameters(), spec.rng(1)), campaign.name, campaign.guidance


def capture_episode(args: argparse.Namespace) -> int:
    """Run the capture episode; exit 0 when captured without contact, 1 otherwise."""
    chosen, name, guidance_name = capture_scenario(args)
    print(f'capture ({name}), {guidance_name} guidance, seed {args.seed}: '
          f'{chosen.base_mode.replace("_", "-")} base, target drift '
          f'{list(chosen.target_velocity)} m/s, spin {list(chosen.target_omega_deg)} deg/s, '
          f'grasp point {list(chosen.grasp_point)} m '
          f'({"reachable" if reachable(chosen) else "not reachable"} in {chosen.duration:g} s)')
    guidance, safety = build_capture_guidance(chosen, guidance_name)
    start = time.perf_counter()
    result = run_capture(chosen, guidance)
    wall = time.perf_counter() - start
    out = Path(args.out)
    figure = plot_capture(result, out / 'capture.png', chosen.capture_radius,
                          f'{name}, {guidance_name}, seed {args.seed}')
    _write_series(result, out / 'capture.csv')
    print(f'{result.t[-1]:.1f} s simulated in {wall:.2f} s wall; smallest clearance '
          f'{result.min_distance * 100:.1f} cm ({result.closest_pair}), joint rates at '
          f'{result.rate_use:.0%} of the limit on average')
    if safety is not None:
        print(f'safety filter: {safety.stats}')
    success, cause = outcome(result)
    if success:
        print(f'verdict: SUCCESS: captured at {result.capture_time:.1f} s, no contact')
    else:
        print(f'verdict: FAILURE ({cause}): {result.collision_samples} samples in contact, '
              f'the ee {result.final_distance * 100:.1f} cm from the grasp point at the end')
    print(f'figure: {figure}')
    return 0 if success else 1


def _write_series(result: CaptureResult, path: Path) -> None:
    with path.open('w', newline='') as stream:
        writer = csv.writer(stream)
        writer.writerow(['t_s', 'ee_distance_m', 'clearance_m'])
        writer.writerows(zip(result.t, result.ee_distance, result.clearance, strict=True))
