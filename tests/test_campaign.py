"""Campaigns across processes: reproducible runs, a raising run, resume after SIGKILL, the report.

Short episodes (10-20 s) on local worker processes; the ROS-backend and Ray tests are in
``test_campaign_backends.py``.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from episode_loop.tasks.motion_sync import MotionSyncScenario
from monte_carlo.campaign import Options, load_campaign, run_campaign
from monte_carlo.core.results import read_rows, unescape
from monte_carlo.core.scenario_file import run_spec
from monte_carlo.motion_sync_system import scenario_of
from spacegnc.cli import main
from spacegnc_util.core.dataclass_io import from_dict

#: What differs between two runs of the same spec: the wall time.
VOLATILE = ('wall_s',)


def same_rows(a: dict, b: dict) -> bool:
    return {k: v for k, v in a.items() if k not in VOLATILE} == {
        k: v for k, v in b.items() if k not in VOLATILE}


@pytest.fixture(scope='module')
def campaign_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp('mc') / 'motion_sync'
    assert main(['mc', 'motion_sync', '--runs', '4', '--duration', '15', '--seed', '5',
                 '--workers', '2', '--out', str(out)]) == 0
    return out


def test_a_campaign_writes_every_run_once_and_any_run_reruns_alone(campaign_dir, tmp_path,
                                                                   capsys):
    rows = read_rows(campaign_dir / 'results.csv')
    assert sorted(int(row['run']) for row in rows) == [0, 1, 2, 3]
    assert len({row['seed'] for row in rows}) == 4
    assert all(float(row['duration']) == 15.0 and row['cause'] for row in rows)  # 15 s: no hold
    alone = tmp_path / 'alone'
    assert main(['mc', 'motion_sync', '--only', '2', '--duration', '15', '--seed', '5',
                 '--out', str(alone)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == 'success 0/1 = 0.0 % (95 % Wilson ' \
        'interval 0.0–79.3 %)'
    (again,) = read_rows(alone / 'results.csv')
    assert same_rows(again, next(row for row in rows if row['run'] == '2'))
    # Its resolved scenario is kept, for spacegnc episode / launch.
    campaign = load_campaign('motion_sync', seed=5, values={'duration': 15.0})
    written = yaml.safe_load((alone / 'runs' / 'run_00002' / 'scenario.yaml').read_text())
    assert from_dict(MotionSyncScenario, written) == scenario_of(run_spec(campaign, 2))


def test_the_report_has_the_verdict_and_the_figures(campaign_dir, capsys):
    for png in ('times.png', 'envelopes.png', 'success_vs_omega_trg_deg.png'):
        (campaign_dir / png).unlink()
    assert main(['report', str(campaign_dir)]) == 0
    assert capsys.readouterr().out.strip() == f'report: {campaign_dir / "report.md"}'
    report = (campaign_dir / 'report.md').read_text()
    assert 'success 0/4 = 0.0 % (95 % Wilson interval 0.0–49.0 %)' in report
    assert '| never_inside | 4 |' in report               # 15 s: too short to enter
    for png in ('times.png', 'envelopes.png', 'success_vs_omega_trg_deg.png'):
        assert (campaign_dir / png).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
        assert f'({png})' in report


def test_a_run_that_raises_is_a_failed_row_with_its_traceback_and_the_rest_go_on(tmp_path):
    # A standoff drawn below zero is refused by the scenario: a run that raises, in ~1/3 runs.
    scenario = tmp_path / 'raising.yaml'
    scenario.write_text('system: motion_sync\nfixed: {duration: 9.0}\ndistributions:\n'
                        '  standoff: {dist: normal, mean: 0.4, sigma: 0.9}\n')
    campaign = load_campaign(str(scenario))
    rate = run_campaign(campaign, tmp_path / 'out', Options(runs=6, workers=2, progress=False))
    rows = read_rows(tmp_path / 'out' / 'results.csv')
    assert sorted(int(row['run']) for row in rows) == list(range(6)) and rate.n == 6
    raised = [row for row in rows if row['cause'] == 'error']
    ran = [row for row in rows if row['cause'] != 'error']
    assert raised and ran
    for row in raised:
        assert float(row['standoff']) < 0 and row['success'] == 'False'
        assert 'standoff: must be >= 0' in unescape(row['traceback'])
        assert unescape(row['traceback']).startswith('Traceback')
    assert all(float(row['standoff']) >= 0 and row['first_entry'] for row in ran)
    assert '## Runs that raised' in (tmp_path / 'out' / 'report.md').read_text()


def test_a_killed_campaign_resumes_redoing_nothing_and_duplicating_nothing(tmp_path):
    out = tmp_path / 'killed'
    command = [sys.executable, '-m', 'spacegnc.cli', 'mc', 'motion_sync', '--runs', '6',
               '--duration', '9', '--workers', '1', '--out', str(out)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    results = out / 'results.csv'
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and (
            not results.is_file() or len(read_rows(results)) < 2):
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)            # the campaign and its worker, at once
    process.wait()
    before = read_rows(results)
    assert 2 <= len(before) < 6
    with results.open('a') as stream:                  # as if killed in the middle of a row
        stream.write('5,123,0.1')
    assert main(['mc', 'motion_sync', '--runs', '6', '--duration', '9', '--workers', '2',
                 '--out', str(out), '--resume']) == 0
    after = read_rows(results)
    assert sorted(int(row['run']) for row in after) == list(range(6))
    assert after[:len(before)] == before               # nothing finished was redone
    # Another campaign may not resume into this folder, and none may overwrite it.
    assert main(['mc', 'motion_sync', '--runs', '6', '--duration', '12', '--out', str(out),
                 '--resume']) == 2
    assert main(['mc', 'motion_sync', '--runs', '6', '--duration', '9', '--out', str(out)]) == 2


def test_the_command_exits_2_naming_the_field(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('system: motion_sync\ndistributions:\n  omega_err_deg: {dist: normal, '
                   'mean: 0, sigma: -1}\n')
    assert main(['mc', str(bad), '--runs', '2', '--out', str(tmp_path / 'out')]) == 2
    assert 'distributions.omega_err_deg: sigma' in capsys.readouterr().err
    assert main(['mc', 'no_such_scenario', '--out', str(tmp_path / 'out')]) == 2
    assert 'motion_sync' in capsys.readouterr().err        # lists the shipped ones
    assert main(['mc', 'motion_sync', '--set', 'target.radius=0', '--runs', '1']) == 2
    assert 'scenario.target: geometry.radius' in capsys.readouterr().err
    assert main(['mc', 'motion_sync', '--record', '1', '--runs', '1',
                 '--out', str(tmp_path / 'rec')]) == 2
    assert 'record' in capsys.readouterr().err
