"""A campaign's report as one self-contained HTML page: ``report.html`` beside its results.

Opens from disk, mailed or archived alone: the figures are embedded as base64 PNG (the same
files ``report.md`` links), the styles inline, nothing fetched. It holds the verdict with its
Wilson interval, the tables of ``report.md`` (failure causes, time statistics, success against
each sampled parameter with Wilson intervals per bin), the scenario as run, the episode
duration, links to the recorded bags, and every failed run with its cause (a run that raised:
the last line of its traceback) and the command that re-runs it alone. Those commands run the
resolved scenario written beside the report (``scenario.yaml``: the shipped file with the
command line's ``--duration``/``--set``/``--seed``/``--guidance`` written in), so they need
nothing but the campaign folder.
"""

from __future__ import annotations

import base64
import html
import os
import re
import shlex
from pathlib import Path
from typing import Any

import yaml

from .core.results import unescape
from .core.statistics import Bin

HTML_FILE = 'report.html'
SCENARIO_FILE = 'scenario.yaml'
STYLE = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}th,td{border:1px solid #bbb;padding:3px 8px}
th{background:#eee}td.n{text-align:right}pre{background:#f6f6f6;padding:0.6em;overflow-x:auto}
img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.verdict{font-size:1.3em}
.fail{color:#a00}"""


def scenario_data(campaign: dict) -> dict[str, Any]:
    """The scenario file of the campaign as it ran (``campaign.json``'s resolved values)."""
    scenario = campaign['file']
    return {'system': campaign['system'], 'description': scenario.get('description', ''),
            'guidance': campaign['guidance'], 'seed': campaign['seed'],
            'runs': campaign['runs'], 'fixed': scenario.get('fixed') or {},
            'randomisation': scenario.get('randomisation') or {},
            'distributions': scenario.get('distributions') or {}}


def rerun_command(out: Path, campaign: dict, run: int) -> str:
    """The command that redoes run ``run`` alone, identically (same seed and draw)."""
    return shlex.join(['spacegnc', 'mc', str(out / SCENARIO_FILE), '--only', str(run),
                       '--backend', campaign['backend'],
                       '--out', str(out / 'rerun' / f'run_{run:05d}')])


def _table(head: list[str], rows: list[list[Any]]) -> str:
    def cell(value: Any) -> str:
        numeric = isinstance(value, (int, float)) and not isinstance(value, bool)
        return f'<td class="n">{value}</td>' if numeric else f'<td>{value}</td>'
    return ('<table><tr>' + ''.join(f'<th>{html.escape(h)}</th>' for h in head) + '</tr>'
            + ''.join('<tr>' + ''.join(cell(v) for v in row) + '</tr>' for row in rows)
            + '</table>')


def _figure(path: Path, name: str = '') -> str:
    data = base64.b64encode(path.read_bytes()).decode('ascii')
    name = html.escape(name or path.name)
    return (f'<figure><img alt="{name}" src="data:image/png;base64,{data}">'
            f'<figcaption>{name}</figcaption></figure>')


def _cause(row: dict[str, str]) -> str:
    if row['cause'] == 'error' and row.get('traceback'):
        last = unescape(row['traceback']).strip().splitlines()[-1]
        return f'error: {html.escape(last)}'
    return html.escape(row['cause'] or 'failed')


def write_html(out: Path, campaign: dict, summary: dict, rows: list[dict[str, str]],
               figures: list[Path], binned: dict[str, list[Bin]],
               labels: dict[str, str] | None = None,
               run_figures: list[tuple[int, Path, str]] = ()) -> Path:
    """Write ``out/scenario.yaml`` and ``out/report.html``; returns the page's path.
    ``labels``: parameter -> its name for a reader (mathtext ``$...$`` left out);
    ``run_figures``: ``(run, PNG, note)`` of the runs shown one by one."""
    labels = labels or {}
    out = Path(out).resolve()
    scenario = scenario_data(campaign)
    scenario_text = yaml.safe_dump(scenario, sort_keys=False)
    (out / SCENARIO_FILE).write_text(scenario_text)
    esc = html.escape
    low, high = summary['wilson_95']
    duration = scenario['fixed'].get('duration')
    parts = [f'<h1>Campaign {esc(campaign["scenario"])}</h1>',
             f'<p>System <code>{esc(campaign["system"])}</code>, guidance '
             f'<code>{esc(str(campaign["guidance"]))}</code>, backend '
             f'<code>{esc(campaign["backend"])}</code>, campaign seed {campaign["seed"]}, '
             f'{len(rows)} of {campaign["runs"]} runs done; episode duration '
             + (f'{float(duration):g} s' if duration is not None else "the system's default")
             + '.</p>',
             f'<p class="verdict"><b>{esc(summary["verdict"])}</b></p>',
             _table(['runs', 'successes', 'success rate', '95 % Wilson low', '95 % Wilson high'],
                    [[len(rows), summary['successes'], f'{100 * summary["success_rate"]:.1f} %',
                      f'{100 * low:.1f} %', f'{100 * high:.1f} %']])]
    if summary['causes']:
        parts += ['<h2>Failure causes</h2>', _table(
            ['cause', 'runs'], [[esc(c), n] for c, n in sorted(summary['causes'].items())])]
    timed = [(name, summary[key]) for name, key in (
        ('first entry [s]', 'first_entry_s'), ('longest inside [s]', 'longest_inside_s'),
        ('smallest GJM singular value', 'min_singular_value'),
        ('smallest clearance [m]', 'min_clearance_m'), ('wall per run [s]', 'wall_s'))
        if summary.get(key)]
    if timed:
        parts += ['<h2>Statistics</h2>', _table(
            ['quantity', 'runs', 'mean', 'median', 'min', 'max'],
            [[name, s['n']] + [f'{s[k]:.3f}' for k in ('mean', 'median', 'min', 'max')]
             for name, s in timed])]
    for parameter, bins in binned.items():
        label = re.sub(r'\s*\$[^$]*\$', '', labels.get(parameter, ''))
        parts += [f'<h2>Success against {esc(label) + " " if label else ""}'
                  f'<code>{esc(parameter)}</code></h2>', _table(
            ['bin', 'runs', 'success', '95 % Wilson'],
            [[f'{b.low:.4g} – {b.high:.4g}', b.rate.n, f'{100 * b.rate.value:.1f} %',
              f'{100 * b.rate.low:.1f}–{100 * b.rate.high:.1f} %'] for b in bins])]
    if figures:
        parts += ['<h2>Figures</h2>'] + [_figure(path) for path in figures]
    if run_figures:
        parts.append('<h2>Runs one by one</h2><p>The first runs and every failed one (up to '
                     f'{len(run_figures)} here): joints against their limits, efforts against '
                     'saturation, errors against thresholds, the smallest singular value, the '
                     'paths.</p>')
        for run, path, note in run_figures:
            parts += [f'<h3>Run {run}</h3><p>{esc(note)}</p>',
                      _figure(path, Path(path).resolve().relative_to(out).as_posix())]
    failed = [row for row in rows if row['success'] != 'True']
    parts.append(f'<h2>Failed runs ({len(failed)})</h2>')
    if failed:
        parts.append(_table(['run', 'seed', 'cause', 're-run it alone'], [
            [int(row['run']), esc(row['seed']), f'<span class="fail">{_cause(row)}</span>',
             f'<code>{esc(rerun_command(out, campaign, int(row["run"])))}</code>']
            for row in failed]))
    else:
        parts.append('<p>None.</p>')
    bags = sorted(out.glob('runs/run_*/bag'))
    if bags:
        parts += ['<h2>Recorded bags</h2>', '<ul>'] + [
            f'<li><a href="{esc(bag.relative_to(out).as_posix())}">'
            f'{esc(bag.relative_to(out).as_posix())}</a> '
            f'(<code>spacegnc bag info {esc(str(bag))}</code>)</li>' for bag in bags] + ['</ul>']
    parts += [f'<h2>Scenario</h2><p>As run (<code>{SCENARIO_FILE}</code> beside this page):</p>',
              f'<pre>{esc(scenario_text)}</pre>']
    page = ('<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">'
            f'<title>Campaign {esc(campaign["scenario"])}</title><style>{STYLE}</style></head>'
            '<body>' + '\n'.join(parts) + '</body></html>\n')
    path = out / HTML_FILE
    partial = path.with_suffix('.partial.html')
    partial.write_text(page, encoding='utf-8')
    os.replace(partial, path)
    return path
