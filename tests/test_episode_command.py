"""spacegnc episode (monte_carlo's subcommand): exit codes, the verdict line with the
scenario's thresholds, the figure and the series."""

import csv

from spacegnc.cli import main


def test_episode_writes_the_figure_and_series_and_exits_on_its_verdict(tmp_path, capsys):
    assert main(['episode', '--duration', '60', '--out', str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert 'verdict: SUCCESS: inside 5 cm / 5 cm / 5 deg from' in printed
    png = tmp_path / 'ee_errors.png'
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    rows = list(csv.DictReader((tmp_path / 'ee_errors.csv').open()))
    assert len(rows) == 600 and float(rows[-1]['t_s']) == 60.0
    # Too short to hold 30 s inside: a failed episode exits 1.
    assert main(['episode', '--duration', '21', '--out', str(tmp_path)]) == 1
    assert 'verdict: FAILURE' in capsys.readouterr().out


def test_the_verdict_names_the_scenario_s_thresholds(tmp_path, capsys):
    scenario = tmp_path / 'wide.yaml'
    scenario.write_text('thresholds: {position: 0.1, attitude_deg: 8.0}\n')
    assert main(['episode', str(scenario), '--duration', '60', '--out', str(tmp_path)]) == 0
    assert 'verdict: SUCCESS: inside 10 cm / 10 cm / 8 deg from' in capsys.readouterr().out


def test_bad_input_exits_2_naming_the_field(capsys):
    assert main(['episode', '--omega-deg', 'nan', '--out', '/tmp/unused']) == 2
    assert 'omega_trg_deg' in capsys.readouterr().err


def test_a_duration_off_the_guidance_period_exits_2_naming_it(capsys):
    assert main(['episode', '--duration', '20', '--out', '/tmp/unused']) == 2
    assert 'duration: must be a whole number of guidance periods' in capsys.readouterr().err


def test_the_safety_filter_behind_the_law_and_the_clearance_it_keeps(tmp_path, capsys):
    """``--guidance classical+filter`` with the goal on the target's face: the filter holds the
    ee capsule 3 cm off the body (without it, 6 cm inside), and the episode says so."""
    common = ['episode', '--set', 'standoff=0.0', '--duration', '30', '--out', str(tmp_path)]
    assert main([*common, '--guidance', 'classical+filter']) == 1
    printed = capsys.readouterr().out
    assert 'smallest clearance 0.030 m (link7-body)' in printed
    assert 'safety filter: changed' in printed and 'slack 0 times' in printed
    assert main([*common, '--guidance', 'classical']) == 1
    assert 'm (link7-body): CONTACT' in capsys.readouterr().out


def test_the_filter_is_refused_for_post_grasp(capsys):
    assert main(['episode', 'post_grasp', '--guidance', 'classical+filter', '--duration', '30',
                 '--out', '/tmp/unused']) == 2
    assert 'guidance: the safety filter keeps the arm off the target' in capsys.readouterr().err
