"""spacegnc episode capture: paper 003's case as one in-process episode, the same episode as the
campaign's run, its figure and series, and its bad input (exit 2 naming the field)."""

import csv
from pathlib import Path

import numpy as np
import pytest
from spacegnc.cli import main


def test_a_capture_episode_is_the_campaigns_first_run(tmp_path, capsys):
    """`spacegnc episode capture` and `spacegnc mc capture_cooperative_floating` judge the same
    episode: captured with no contact, at the same time and clearance."""
    assert main(['episode', 'capture', '--out', str(tmp_path / 'episode')]) == 0
    printed = capsys.readouterr().out
    assert 'capture (capture_cooperative_floating), direct+filter guidance' in printed
    assert 'verdict: SUCCESS: captured at' in printed and 'safety filter: changed' in printed
    with (tmp_path / 'episode' / 'capture.csv').open() as stream:
        series = np.array([[float(v) for v in row.values()] for row in csv.DictReader(stream)])
    assert (tmp_path / 'episode' / 'capture.png').stat().st_size > 10_000
    assert series[-1, 1] < 0.05 and series[:, 2].min() > 0.0     # captured, never in contact
    assert main(['mc', 'capture_cooperative_floating', '--out', str(tmp_path / 'mc')]) == 0
    with (tmp_path / 'mc' / 'results.csv').open() as stream:
        (row,) = csv.DictReader(stream)
    assert float(row['capture_time']) == pytest.approx(series[-1, 0], abs=1e-9)
    assert float(row['min_distance']) == pytest.approx(series[:, 2].min(), abs=1e-12)


def test_a_field_set_and_a_guidance_change_the_episode(tmp_path, capsys):
    assert main(['episode', 'capture_noncooperative_flying', '--guidance', 'direct',
                 '--set', 'target_velocity=[0.0, 0.0, 0.0]', '--duration', '2',
                 '--out', str(tmp_path)]) == 1
    printed = capsys.readouterr().out
    assert 'direct guidance' in printed and 'free-flying base' in printed
    assert 'target drift [0.0, 0.0, 0.0] m/s' in printed and 'safety filter' not in printed
    assert 'verdict: FAILURE (timeout)' in printed and '2.0 s simulated' in printed


@pytest.mark.parametrize(('arguments', 'field'), [
    (['--omega-deg', '1'], 'omega_deg'),
    (['--guidance', 'ppo'], 'guidance'),
    (['--set', 'base_mode=orbiting'], 'base_mode'),
    (['--set', 'grasp_point=[0.75, 0.0, 0.5]'], 'grasp_point'),
    (['--seed', '-1'], 'seed'),
])
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, arguments, field):
    assert main(['episode', 'capture', *arguments, '--out', str(tmp_path / 'out')]) == 2
    assert f'{field}: ' in capsys.readouterr().err
    assert not (tmp_path / 'out').exists()


def test_a_capture_graph_is_refused_with_exit_2(tmp_path, capsys):
    assert main(['launch', 'capture', '--out', str(tmp_path / 'out')]) == 2
    assert 'in process only' in capsys.readouterr().err


def test_a_capture_campaign_file_is_told_by_its_system(tmp_path, capsys):
    case = Path(__file__).parents[1] / 'src/monte_carlo/scenarios/capture_cooperative_flying.yaml'
    assert main(['episode', str(case), '--out', str(tmp_path)]) == 0
    assert 'capture (capture_cooperative_flying)' in capsys.readouterr().out
