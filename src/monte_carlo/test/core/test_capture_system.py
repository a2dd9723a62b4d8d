"""The capture campaign system: paper 003's shipped cases, their checks, rows and table."""

import csv

import pytest
from monte_carlo.campaign import load_campaign, shipped_scenarios
from monte_carlo.capture_system import SYSTEM, scenario_of
from monte_carlo.capture_table import main as table_main
from monte_carlo.core.scenario_file import parse_campaign, run_spec
from monte_carlo.core.systems import get_system

CASES = [f'capture_{target}_{mode}{suffix}' for target in ('cooperative', 'noncooperative')
         for mode in ('flying', 'floating') for suffix in ('', '_random')]


def campaign(**data):
    return parse_campaign({'system': 'capture', 'guidance': 'resolved_rate', **data}, 'test')


def test_the_system_is_installed_and_ships_the_eight_campaigns():
    assert get_system('capture') is SYSTEM
    assert set(CASES) <= set(shipped_scenarios())
    for name in CASES:
        spec = load_campaign(name)
        SYSTEM.validate(spec)
        assert spec.runs >= (1000 if name.endswith('_random') else 1)


def test_a_random_draw_is_centred_on_the_file_case():
    spec = load_campaign('capture_noncooperative_floating_random')
    run = run_spec(spec, 3)
    drawn = scenario_of(spec, run.parameters(), run.rng(1))
    assert drawn.base_mode == 'free_floating'
    assert abs(drawn.target_com[1] + 1.0) <= 0.1
    assert drawn == scenario_of(spec, run.parameters(), run_spec(spec, 3).rng(1))


@pytest.mark.parametrize('data, message', [
    ({'guidance': 'classical'}, 'guidance: a capture campaign runs one of'),
    ({'fixed': {'base_mode': 'held'}}, 'base_mode'),
    ({'fixed': {'array': {'name': 'array', 'size': [0.0, 1.0, 0.1]}}}, 'array.size'),
    ({'fixed': {'grasp_point': [0.75, 0.0, 0.5]}}, 'grasp_point'),
    ({'randomisation': {'com': -0.1}}, 'randomisation.com'),
])
def test_a_bad_file_is_one_error_naming_the_field(data, message):
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        SYSTEM.validate(campaign(**data))


def test_rows_and_the_table(tmp_path, capsys):
    spec = campaign(guidance='direct+filter', runs=1)
    rows = list(SYSTEM.run_batch([run_spec(spec, 0)]))
    (row,) = rows
    assert row['success'] and row['reachable'] and not row['collided']
    assert row['capture_time'] < 10.0 and row['filter_changed'] >= 0
    folder = tmp_path / 'capture_cooperative_flying__direct+filter'
    folder.mkdir()
    with (folder / 'results.csv').open('w', newline='') as stream:   # as the runner writes
        writer = csv.DictWriter(stream, fieldnames=list(row))
        writer.writeheader()
        writer.writerows(rows)
    assert table_main([str(tmp_path), '--figure', str(tmp_path / 'h.png')]) == 0
    out = capsys.readouterr().out
    assert '| cooperative_flying | direct+filter | 1 | 1 | 1/1 = 100.0 %' in out
    assert not (tmp_path / 'h.png').exists()            # one run: no histogram
