"""The docking campaign system (multi_agent_docking.campaign) in the campaign runner's specs:
rows per run, a run alone equals it in a batch, bad values."""

import math

import pytest
from monte_carlo.core.scenario_file import parse_campaign, run_spec
from multi_agent_docking.campaign import SYSTEM


def _campaign(**fixed):
    return parse_campaign({'system': 'docking', 'guidance': 'lqr', 'seed': 3, 'runs': 6,
                           'fixed': fixed}, 'test')


def test_rows_carry_the_columns_and_a_run_alone_is_the_same_run():
    campaign = _campaign(spin_deg=0.0)
    SYSTEM.validate(campaign)
    specs = [run_spec(campaign, i) for i in range(6)]
    rows = {row['run']: row for row in SYSTEM.run_batch(specs)}
    assert sorted(rows) == list(range(6))
    for row in rows.values():
        assert set(SYSTEM.columns) <= set(row) and isinstance(row['success'], bool)
        assert row['fuel_mean'] == pytest.approx(sum(row[f'fuel_{i}'] for i in range(3)) / 3)
        assert math.isnan(row['dock_time']) is not row['success']
    alone = next(iter(SYSTEM.run_batch([specs[4]])))
    assert (alone['success'], alone['cause']) == (rows[4]['success'], rows[4]['cause'])
    assert alone['min_distance'] == pytest.approx(rows[4]['min_distance'], rel=1e-12)


@pytest.mark.parametrize(('fixed', 'field'), [
    ({'comm': {'position_sigma': -1.0}}, 'position_sigma'),
    ({'task': {'steps': 0}}, 'steps'),
    ({'task': {'bogus': 1}}, 'task.bogus'),
    ({'wind': 3}, 'fixed.wind'),
    ({'stop_on_collision': 'no'}, 'stop_on_collision'),
    ({'heard_filter': 1}, 'heard_filter'),
])
def test_bad_values_name_the_field(fixed, field):
    with pytest.raises(ValueError, match=field):
        SYSTEM.validate(_campaign(**fixed))


def test_unknown_guidance_is_named():
    campaign = parse_campaign({'system': 'docking', 'guidance': '/no/such/folder'}, 'test')
    with pytest.raises(ValueError, match='guidance'):
        SYSTEM.validate(campaign)
