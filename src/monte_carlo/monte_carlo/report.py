"""A campaign's report from its folder alone: ``summary.json``, ``report.md``, PNG figures and
``report.html`` (self-contained, :mod:`.html_report`).

Reads ``campaign.json``, ``results.csv`` and ``series/``, so ``spacegnc report DIR`` rebuilds
it at any time, also from a campaign that was killed half-way.
"""

from __future__ import annotations

import json
import math
import os
from collections import Counter
from pathlib import Path

import numpy as np

from .core.results import RESULTS_FILE, SERIES_DIR, read_rows, unescape
from .core.statistics import success_by_bin, success_rate
from .figures import plot_envelopes, plot_histograms, plot_success_vs
from .html_report import write_html

#: Series (key in series/*.npz) -> label, scale to the plotted unit, threshold key.
SERIES = {'along': (r'$e_{p,ax}$ [cm]', 100.0, 'position'),
          'across': (r'$e_{p,tx}$ [cm]', 100.0, 'position'),
          'attitude': (r'$e_\alpha$ [deg]', 180.0 / math.pi, 'attitude'),
          # paper 001's ball joint (Fig. 10): the ee's own attitude error and the joint angle
          'ee_attitude': (r'$e_{\alpha,ee}$ [deg]', 180.0 / math.pi, 'attitude'),
          'joint_angle': (r'ball joint [deg]', 180.0 / math.pi, '')}


def _floats(rows: list[dict[str, str]], column: str) -> np.ndarray:
    def value(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            return math.nan
    return np.array([value(row.get(column, '')) for row in rows], dtype=float)


def _stats(values: np.ndarray) -> dict[str, float] | None:
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    return {'n': int(values.size), 'mean': float(values.mean()),
            'median': float(np.median(values)), 'min': float(values.min()),
            'max': float(values.max())}


def summarise(campaign: dict, rows: list[dict[str, str]]) -> dict:
    """The campaign's numbers: rate and interval, causes, time statistics, wall time."""
    success = [row['success'] == 'True' for row in rows]
    rate = success_rate(sum(success), len(rows))
    return {
        'scenario': campaign['scenario'], 'system': campaign['system'],
        'guidance': campaign['guidance'], 'backend': campaign['backend'],
        'seed': campaign['seed'], 'runs_planned': campaign['runs'], 'runs_done': len(rows),
        'successes': rate.successes, 'success_rate': rate.value, 'wilson_95': [rate.low,
                                                                               rate.high],
        'verdict': str(rate),
        'causes': dict(Counter(row['cause'] for row in rows if row['success'] != 'True')),
        'first_entry_s': _stats(_floats(rows, 'first_entry')),
        'longest_inside_s': _stats(_floats(rows, 'longest_inside')),
        'min_singular_value': _stats(_floats(rows, 'min_singular_value')),
        'min_clearance_m': _stats(_floats(rows, 'min_clearance')),
        'contact_runs': _contacts(rows),
        'wall_s': _stats(_floats(rows, 'wall_s')),
    }


def _contacts(rows: list[dict[str, str]]) -> dict[str, float] | None:
    """Runs whose arm touched the target or its base (smallest clearance < 0), with the
    Wilson 95 % upper bound on that rate; None where no clearance was measured."""
    clearance = _floats(rows, 'min_clearance')
    measured = clearance[np.isfinite(clearance)]
    if measured.size == 0:
        return None
    rate = success_rate(int((measured < 0.0).sum()), int(measured.size))
    return {'runs': rate.successes, 'of': int(measured.size), 'upper_95': rate.high}


def _envelope(out: Path, rows: list[dict[str, str]], thresholds: dict[str, float]) -> Path | None:
    runs = [out / SERIES_DIR / f'run_{int(row["run"]):05d}.npz' for row in rows]
    loaded = [np.load(path) for path in runs if path.is_file()]
    loaded = [data for data in loaded if data['t'].size]
    if not loaded:
        return None
    longest = max(loaded, key=lambda data: data['t'].size)['t']
    series = {}
    for key, (label, scale, limit) in SERIES.items():
        if key not in loaded[0]:
            continue
        grid = np.full((len(loaded), longest.size), np.nan)
        for i, data in enumerate(loaded):
            grid[i, :data[key].size] = data[key] * scale
        series[label] = (grid, thresholds[limit] if limit in thresholds else None)
    return plot_envelopes(longest, series, out / 'envelopes.png',
                          f'{len(loaded)} runs: median, 5-95 %, min-max')


def _thresholds(campaign: dict) -> dict[str, float]:
    """The success thresholds in the plotted units (motion_sync's; others have none)."""
    if campaign['system'] != 'motion_sync':
        return {}
    from episode_loop.core.pose_errors import Thresholds
    fixed = campaign['file']['fixed'].get('thresholds', {})
    thresholds = Thresholds(**fixed)
    return {'position': thresholds.position * 100, 'attitude': thresholds.attitude_deg}


def parameter_labels(campaign: dict) -> dict[str, str]:
    """Parameter -> its name as a reader knows it, with its unit: the system's ``labels``
    (optional: a system without them is labelled with its column names)."""
    from .core.systems import get_system
    try:
        return dict(getattr(get_system(campaign['system']), 'labels', {}))
    except ValueError:     # a folder of a system not installed here: the report still builds
        return {}


#: Runs that get their own page of panels: the first ones, and every failed one, up to a cap
#: (each is re-simulated in process when the report is written).
RUN_FIGURES_FIRST = 3
RUN_FIGURES_MAX = 20


def _run_figures(out: Path, campaign: dict, rows: list[dict[str, str]], title: str
                 ) -> list[tuple[int, Path, str]]:
    """``(run, figure, note)`` for the first runs and the failed ones, through the system's
    ``run_figure`` (optional: a system without one gets none)."""
    from .core.scenario_file import parse_campaign
    from .core.systems import get_system
    from .html_report import scenario_data

    try:
        system = get_system(campaign['system'])
    except ValueError:
        return []
    if not hasattr(system, 'run_figure'):
        return []
    spec = parse_campaign(scenario_data(campaign), campaign['scenario'])
    chosen = sorted((r for r in rows if r['cause'] != 'error' and (
        int(r['run']) < RUN_FIGURES_FIRST or r['success'] != 'True')),
        key=lambda r: int(r['run']))[:RUN_FIGURES_MAX]
    figures = []
    for row in chosen:
        run = int(row['run'])
        path = out / 'runs' / f'run_{run:05d}' / 'episode.png'
        verdict = system.run_figure(spec, run, path, f'{title}, run {run}')
        same = (str(verdict.success) == row['success'] and verdict.cause == row['cause'])
        note = 're-simulated in process: the same verdict as the run' if same else (
            f're-simulated in process: {verdict.cause or "success"}, the run: '
            f'{row["cause"] or "success"} (not the same episode: see the campaign backend)')
        figures.append((run, path, note))
    return figures


def write_report(out: Path) -> Path:
    """Write ``summary.json``, ``report.md``, the figures and ``report.html`` (with
    ``scenario.yaml``) into ``out``; returns report.md."""
    out = Path(out)
    try:
        campaign = json.loads((out / 'campaign.json').read_text())
        rows = read_rows(out / RESULTS_FILE)
    except (OSError, ValueError) as exc:
        raise ValueError(f'results: {out} is not a campaign folder ({exc})') from None
    summary = summarise(campaign, rows)
    (out / 'summary.json').write_text(json.dumps(summary, indent=2) + '\n')
    title = f'{campaign["scenario"]}, {campaign["guidance"]} guidance'
    lines = [f'# Campaign {campaign["scenario"]}', '',
             f'System `{campaign["system"]}`, guidance `{campaign["guidance"]}`, backend '
             f'`{campaign["backend"]}`, campaign seed {campaign["seed"]}, '
             f'{len(rows)} of {campaign["runs"]} runs done.', '',
             f'**{summary["verdict"]}**', '']
    if summary['causes']:
        lines += ['| failure cause | runs |', '|---|---|']
        lines += [f'| {cause} | {n} |' for cause, n in sorted(summary['causes'].items())]
        lines.append('')
    timed = [(name, summary[key]) for name, key in (
        ('first entry (s)', 'first_entry_s'), ('longest inside (s)', 'longest_inside_s'),
        ('smallest GJM singular value', 'min_singular_value'),
        ('smallest clearance to the target and base (m)', 'min_clearance_m'),
        ('wall per run (s)', 'wall_s'))
        if summary[key]]
    if summary['contact_runs']:
        contact = summary['contact_runs']
        lines += [f'Arm in contact with the target or its base in {contact["runs"]} of '
                  f'{contact["of"]} runs (Wilson 95 % upper bound {contact["upper_95"]:.1%}).',
                  '']
    if timed:
        lines += ['| quantity | runs | mean | median | min | max |', '|---|---|---|---|---|---|']
        lines += [f'| {name} | {s["n"]} | {s["mean"]:.3f} | {s["median"]:.3f} | '
                  f'{s["min"]:.3f} | {s["max"]:.3f} |' for name, s in timed]
        lines.append('')
    figures = []
    if rows and 'first_entry' in rows[0]:
        figures.append(plot_histograms(
            {'first entry [s]': _floats(rows, 'first_entry'),
             'longest time inside [s]': _floats(rows, 'longest_inside')},
            out / 'times.png', title))
    envelope = _envelope(out, rows, _thresholds(campaign))
    if envelope is not None:
        figures.append(envelope)
    success = np.array([row['success'] == 'True' for row in rows])
    labels = parameter_labels(campaign)
    binned = {}
    for parameter in campaign['parameters']:
        values = _floats(rows, parameter)
        if np.unique(values[np.isfinite(values)]).size < 2:
            continue
        bins = binned[parameter] = success_by_bin(values, success)
        figures.append(plot_success_vs(bins, out / f'success_vs_{parameter}.png',
                                       labels.get(parameter, parameter), title))
        lines += [f'Success against `{parameter}`:', '', '| bin | runs | success | 95 % Wilson |',
                  '|---|---|---|---|']
        lines += [f'| {b.low:.4g} – {b.high:.4g} | {b.rate.n} | {100 * b.rate.value:.1f} % | '
                  f'{100 * b.rate.low:.1f}–{100 * b.rate.high:.1f} % |' for b in bins]
        lines.append('')
    lines += [f'![{path.stem}]({path.name})' for path in figures]
    errors = [row for row in rows if row['cause'] == 'error']
    if errors:
        lines += ['', '## Runs that raised', '']
        for row in errors:
            lines += [f'Run {row["run"]} (seed {row["seed"]}):', '', '```',
                      unescape(row['traceback']).rstrip(), '```', '']
    path = out / 'report.md'
    partial = path.with_suffix('.partial')
    partial.write_text('\n'.join(lines).rstrip() + '\n')
    os.replace(partial, path)
    write_html(out, campaign, summary, rows, figures, binned, labels,
               _run_figures(out, campaign, rows, title))
    return path
