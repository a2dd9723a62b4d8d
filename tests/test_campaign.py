"""Campaigns across processes: reproducible runs, a raising run, resume after SIGKILL, the report;
bad input refused before anything is written; no process outlives a SIGKILLed campaign.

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


@pytest.mark.parametrize(('argv', 'field'), [
    (['--runs', '1000000000000'], 'runs: expected an integer >= 1 and <= 1000000'),
    (['--duration', '1e30'], 'scenario.duration: must be <= 86400 s'),
    (['--set', 'locks=[{joint: 42}]'], 'locks[0].joint: must be an arm joint 1..7, got 42'),
    (['--seed', '-1'], 'seed: expected an integer >= 0'),
    (['--record', '-5', '--backend', 'ros'], 'record: expected an integer >= -1'),
    (['--only', '-1'], 'only: expected an integer >= 0'),
    (['--workers', '0'], 'workers: expected an integer >= 1'),
    (['--workers', '100000'], 'workers: expected an integer >= 1 and <='),
])
def test_bad_input_exits_2_naming_the_field_and_writes_nothing(tmp_path, capsys, argv, field):
    out = tmp_path / 'out'
    start = time.monotonic()
    assert main(['mc', 'motion_sync', '--runs', '2', *argv, '--out', str(out)]) == 2
    assert time.monotonic() - start < 30       # refused up front, not after building every run
    err = capsys.readouterr().err.strip()
    assert err.startswith('spacegnc: error: ') and field in err and '\n' not in err
    assert not out.exists()
    # and the same --out then takes a good campaign (nothing left that blocks it)
    assert main(['mc', 'motion_sync', '--runs', '1', '--duration', '3', '--out', str(out)]) == 0


def test_a_scenario_file_with_too_many_runs_or_an_endless_duration_is_refused(tmp_path, capsys):
    for text, field in (('runs: 1000000000000', 'runs: expected an integer >= 0 and <= '),
                        ('fixed: {duration: 1.0e+30}', 'scenario.duration: must be <= '),
                        ('distributions:\n  duration: {dist: choice, values: [30.0, 1.0e+30]}',
                         'distributions.duration = 1e+30: scenario.duration')):
        scenario = tmp_path / 'bad.yaml'
        scenario.write_text(f'system: motion_sync\n{text}\n')
        assert main(['mc', str(scenario), '--runs', '1', '--out', str(tmp_path / 'o')]) == 2
        assert field in capsys.readouterr().err
        assert not (tmp_path / 'o').exists()


def test_a_policy_file_that_is_damaged_or_does_not_fit_exits_2_before_any_run(tmp_path, capsys):
    import torch
    from drl_guidance.core.observation import OBSERVATION_SIZE
    from drl_guidance.core.policy import SHIPPED_POLICY, ActorNetwork, policy_digest, save_policy
    meta = {'observation_size': OBSERVATION_SIZE, 'action_size': 3, 'hidden': [8],
            'activation': 'tanh', 'max_joint_rate': 0.06}
    three = save_policy(tmp_path / 'three.pt', ActorNetwork(OBSERVATION_SIZE, 3, [8]).state_dict(),
                        meta)
    actor = ActorNetwork(OBSERVATION_SIZE, 7, [8]).state_dict()
    endless = {**meta, 'action_size': 7, 'max_joint_rate': float('inf')}
    torch.save({'format': 'spacegnc-policy/1', 'actor': actor,
                'meta': {**endless, 'digest': policy_digest(endless, actor)}}, tmp_path / 'inf.pt')
    flipped = bytearray(SHIPPED_POLICY.read_bytes())
    for i in range(len(flipped) // 2, len(flipped) // 2 + 2000):
        flipped[i] ^= 0x01
    (tmp_path / 'flipped.pt').write_bytes(bytes(flipped))
    for path, reason in ((three, 'meta.action_size is 3, the arm has 7 joints'),
                         (tmp_path / 'inf.pt', 'meta.max_joint_rate must be a finite number'),
                         (tmp_path / 'flipped.pt', 'meta.digest does not match')):
        out = tmp_path / f'out_{path.stem}'
        assert main(['mc', 'motion_sync', '--guidance', str(path), '--runs', '2',
                     '--out', str(out)]) == 2
        err = capsys.readouterr().err
        assert err.startswith('spacegnc: error: guidance: ') and reason in err
        assert not out.exists()


def _children() -> dict[int, list[int]]:
    """Every process's children, from /proc."""
    children: dict[int, list[int]] = {}
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / 'stat').read_text().rsplit(')', 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    return children


def _descendants(pid: int) -> set[int]:
    children, found, todo = _children(), set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _alive(pid: int) -> bool:
    try:
        return (Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]) != 'Z'
    except (OSError, IndexError):
        return False


@pytest.mark.parametrize(('backend', 'processes'), [('inproc', 1), ('ros', 7)])
def test_no_worker_or_node_outlives_a_sigkilled_campaign(tmp_path, backend, processes):
    """SIGKILL the ``spacegnc mc`` process alone (no group kill): its worker (and a
    multiprocessing resource tracker, where the start method has one) and, on the ros backend,
    the run's 6 node processes all die with it (before the fix the worker finished its run, the
    graph its episode)."""
    out = tmp_path / 'killed'
    env = {**os.environ, 'SPACEGNC_DOMAIN_IDS': '140-150'}
    process = subprocess.Popen(
        [sys.executable, '-m', 'spacegnc.cli', 'mc', 'motion_sync', '--runs', '2',
         '--duration', '3600', '--workers', '1', '--backend', backend, '--out', str(out)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    started: set[int] = set()
    try:
        deadline = time.monotonic() + 120
        while len(started := _descendants(process.pid)) < processes:
            assert process.poll() is None, 'the campaign ended before it could be killed'
            assert time.monotonic() < deadline, f'only {len(started)} child processes'
            time.sleep(0.2)
        time.sleep(1.0)                       # the run under way
        started = _descendants(process.pid)
        process.kill()
        process.wait(timeout=10)
        deadline = time.monotonic() + 20
        while (alive := {pid for pid in started if _alive(pid)}) and (
                time.monotonic() < deadline):
            time.sleep(0.1)
        assert not alive, f'{len(alive)} of {len(started)} processes outlived the campaign'
    finally:
        for pid in started | _descendants(process.pid):
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        if process.poll() is None:
            process.kill()


def test_a_worker_killed_mid_campaign_costs_only_its_run(tmp_path):
    """SIGKILL one of two workers of a real ``spacegnc mc`` mid-run: the campaign goes on with
    the other and a new one, redoes that run alone, writes every run once, exits 0 and leaves
    no process (before: BrokenProcessPool stopped the campaign, exit 1, --resume needed)."""
    out = tmp_path / 'out'
    err = tmp_path / 'stderr.txt'
    with err.open('w') as stream:
        process = subprocess.Popen(
            [sys.executable, '-m', 'spacegnc.cli', 'mc', 'motion_sync', '--runs', '6',
             '--duration', '240', '--workers', '2', '--out', str(out)],
            stdout=subprocess.DEVNULL, stderr=stream, start_new_session=True)
    results = out / 'results.csv'
    seen: set[int] = set()
    try:
        deadline = time.monotonic() + 120
        while not results.is_file() or not read_rows(results):    # both workers warm
            assert process.poll() is None and time.monotonic() < deadline, err.read_text()
            time.sleep(0.05)
        time.sleep(0.5)                                           # each in a run of ~3 s
        children = _children().get(process.pid, [])
        assert len(children) == 2, children
        seen = _descendants(process.pid)
        os.kill(children[0], signal.SIGKILL)
        assert process.wait(timeout=180) == 0, err.read_text()[-3000:]
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    log = err.read_text()
    (line,) = [x for x in log.splitlines() if 'redoing' in x]
    assert f'worker pid {children[0]} killed by SIGKILL during run(s) ' in line, log
    rows = read_rows(results)
    assert sorted(int(row['run']) for row in rows) == list(range(6))     # each once
    assert not any(row['cause'] == 'error' for row in rows)
    assert not {pid for pid in seen if _alive(pid)}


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
