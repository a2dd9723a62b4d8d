"""The docking fuel sweep: one row per policy folder from real campaigns, its table and
trade-off figure, and a folder without a policy refused by name."""

import csv
import math

import pytest
from monte_carlo import docking_fuel_sweep
from multi_agent_docking.campaign import shipped_policy


def test_a_sweep_of_the_shipped_actors_writes_its_row_table_and_figure(tmp_path):
    assert docking_fuel_sweep.main(['mappo', '--runs', '6', '--out', str(tmp_path)]) == 0
    with (tmp_path / 'sweep.csv').open() as stream:
        rows = list(csv.DictReader(stream))
    assert [r['label'] for r in rows] == ['shipped']
    row = rows[0]
    assert (row['fuel_l1'], row['mean_fuel_l1'], row['policy']) == ('0.0', '0.0',
                                                                      str(shipped_policy()))
    assert 0.0 <= float(row['success_low']) <= float(row['success']) <= 100.0
    fuel = float(row['fuel'])
    assert math.isnan(fuel) or fuel > 0.0
    assert (tmp_path / 'tradeoff.png').stat().st_size > 0
    assert '| shipped | 0 | 0 |' in (tmp_path / 'sweep.md').read_text()


def test_a_folder_without_a_policy_is_named(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        docking_fuel_sweep.main([str(tmp_path)])
    assert exit_info.value.code != 0
    assert 'policies' in capsys.readouterr().err
