"""A campaign's ``report.html``: self-contained, every figure embedded, the verdict with its
Wilson interval, the scenario, and a command for each failed run that redoes it identically."""

from __future__ import annotations

import base64
import re
import shlex
from pathlib import Path

import pytest
from monte_carlo.core.results import read_rows
from spacegnc.cli import main

VOLATILE = ('wall_s',)


@pytest.fixture(scope='module')
def campaign_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp('mc') / 'motion_sync'
    assert main(['mc', 'motion_sync', '--runs', '3', '--duration', '6', '--seed', '11',
                 '--workers', '1', '--out', str(out)]) == 0
    return out


def test_the_page_embeds_every_figure_and_fetches_nothing(campaign_dir):
    page = (campaign_dir / 'report.html').read_text(encoding='utf-8')
    figures = sorted(campaign_dir.glob('*.png'))
    assert {p.name for p in figures} >= {'times.png', 'envelopes.png',
                                         'success_vs_omega_trg_deg.png'}
    for png in figures:
        assert base64.b64encode(png.read_bytes()).decode() in page, png.name
    runs = sorted(campaign_dir.glob('runs/run_*/episode.png'))
    assert [p.parent.name for p in runs] == ['run_00000', 'run_00001', 'run_00002']
    for png in runs:
        assert base64.b64encode(png.read_bytes()).decode() in page, png
    assert page.count('src="data:image/png;base64,') == len(figures) + len(runs)
    assert page.count('re-simulated in process: the same verdict as the run') == len(runs)
    # Nothing from the network or beside the page but the bags' links (none recorded here).
    assert re.findall(r'(?:src|href)="(?!data:)', page) == []


def test_the_page_has_the_verdict_the_scenario_and_the_duration(campaign_dir):
    page = (campaign_dir / 'report.html').read_text(encoding='utf-8')
    assert 'success 0/3 = 0.0 % (95 % Wilson interval 0.0–56.1 %)' in page
    assert '<td>0.0 %</td><td>56.1 %</td>' in page           # the Wilson bounds' own cells
    assert 'episode duration 6 s' in page
    assert 'duration: 6.0' in page and 'system: motion_sync' in page
    assert '<h2>Success against target spin rate [deg/s] <code>omega_trg_deg</code></h2>' in page


def test_each_failed_run_is_listed_with_its_cause_and_reruns_identically(campaign_dir, capsys):
    rows = read_rows(campaign_dir / 'results.csv')
    page = (campaign_dir / 'report.html').read_text(encoding='utf-8')
    commands = re.findall(r'<code>(spacegnc mc [^<]*)</code>', page)
    assert len(commands) == len(rows) == 3                    # 6 s: every run fails
    for row in rows:
        assert f'<span class="fail">{row["cause"]}</span>' in page
    argv = shlex.split(commands[1])
    assert argv[argv.index('--only') + 1] == rows[1]['run']
    assert main(argv[1:]) == 0
    out = Path(argv[argv.index('--out') + 1])
    (again,) = read_rows(out / 'results.csv')
    original = next(row for row in rows if row['run'] == again['run'])
    assert {k: v for k, v in again.items() if k not in VOLATILE} == {
        k: v for k, v in original.items() if k not in VOLATILE}


def test_the_run_figures_simulation_is_the_campaigns_episode():
    """Recording the states for a run's figure changes nothing of the episode."""
    import numpy as np
    from drl_guidance.core.selection import build_guidance
    from episode_loop.core.run import run_episode
    from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
    from monte_carlo.run_figures import simulate

    setup = episode_setup(MotionSyncScenario(duration=6.0))
    plain = run_episode(setup, build_guidance(setup.guidance))
    observed, detail = simulate(setup, build_guidance(setup.guidance))
    for series in ('t', 'along', 'across', 'attitude'):
        np.testing.assert_array_equal(getattr(observed, series), getattr(plain, series))
    assert detail.t.shape == (21,) and detail.q.shape == (21, 7) and detail.wrench.shape == (21, 6)
    assert np.all(np.abs(detail.tau) <= setup.controller.config.max_joint_torque)


def test_a_recorded_bag_is_linked_from_the_page(campaign_dir, tmp_path):
    import shutil

    copy = tmp_path / 'campaign'
    shutil.copytree(campaign_dir, copy, ignore=shutil.ignore_patterns('rerun'))
    (copy / 'runs' / 'run_00001' / 'bag').mkdir(parents=True)
    assert main(['report', str(copy)]) == 0
    page = (copy / 'report.html').read_text(encoding='utf-8')
    assert '<a href="runs/run_00001/bag">runs/run_00001/bag</a>' in page


def test_a_campaign_with_a_relative_out_writes_its_page(campaign_dir, tmp_path, monkeypatch):
    """The README's main job gives no --out: the default results/mc/<scenario> is relative
    (its run figures' paths were once compared with the resolved folder and refused)."""
    import shutil

    shutil.copytree(campaign_dir, tmp_path / 'results' / 'campaign',
                    ignore=shutil.ignore_patterns('rerun'))
    monkeypatch.chdir(tmp_path)
    assert main(['report', 'results/campaign']) == 0
    page = (tmp_path / 'results' / 'campaign' / 'report.html').read_text(encoding='utf-8')
    assert page.count('re-simulated in process: the same verdict as the run') == 3
