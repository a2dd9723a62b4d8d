"""Scenario files: strict validation naming the field, run seeds, and paper 000's draw."""

from importlib.metadata import EntryPoint

import numpy as np
import pytest
from episode_loop.tasks.motion_sync import MotionSyncScenario, Randomisation, sample_scenario
from monte_carlo.campaign import load_campaign, shipped_scenarios
from monte_carlo.core.scenario_file import draw, parse_campaign, run_seed, run_spec
from monte_carlo.core.systems import GROUP, get_system, installed
from monte_carlo.motion_sync_system import SYSTEM, scenario_of


def campaign(**data):
    return parse_campaign({'system': 'motion_sync', **data}, 'test')


@pytest.mark.parametrize('data, message', [
    ({'system': 'motion_sync', 'runz': 3}, 'runz: unknown key'),
    ({'system': 'motion_sync', 'seed': 'one'}, 'seed: expected an integer'),
    ({'system': 'motion_sync', 'fixed': [1]}, 'fixed: expected a mapping'),
    ({'system': 'motion_sync', 'distributions': {'omega_err_deg': {
        'dist': 'uniform', 'low': 1.0, 'high': -1.0}}}, 'distributions.omega_err_deg: high'),
    ({'system': 'motion_sync', 'distributions': {'omega_err_deg': {
        'dist': 'normal', 'mean': 0.0, 'sigma': -0.1}}}, 'distributions.omega_err_deg: sigma'),
    ({'system': 'motion_sync', 'distributions': {'omega_err_deg': {
        'dist': 'normal', 'mean': 'zero', 'sigma': 1.0}}}, 'distributions.omega_err_deg.mean'),
    ({'system': 'motion_sync', 'distributions': {'x': {'dist': 'beta'}}}, 'distributions.x.dist'),
    ({'system': 'motion_sync', 'distributions': {'x': {'dist': 'choice', 'values': []}}},
     'distributions.x.values'),
])
def test_a_bad_file_is_one_error_naming_the_field(data, message):
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        parse_campaign(data)


@pytest.mark.parametrize('data, message', [
    ({'fixed': {'target': {'radius': -1.0}}}, 'scenario.target: geometry.radius'),
    ({'fixed': {'duratoin': 60.0}}, 'scenario.duratoin: unknown key'),
    ({'fixed': {'duration': 'long'}}, 'scenario.duration: expected a number'),
    ({'randomisation': {'target_radius': [1.5, 0.5]}}, 'randomisation.target_radius: low'),
    ({'randomisation': {'target_radius': [-0.5, 0.5]}}, 'randomisation.target_radius: radii'),
    ({'randomisation': {'base_offset': -0.1}}, 'randomisation.base_offset: must be >= 0'),
    ({'distributions': {'target.radius': {'dist': 'uniform', 'low': 0.0, 'high': 1.0}},
      'randomisation': None},
     'distributions.target.radius = 0.0: scenario.target: geometry.radius'),
    ({'distributions': {'servicer.payload.mas': {'dist': 'fixed', 'value': 3.0}}},
     'servicer.payload.mas: unknown key'),
    ({'guidance': 'no/such/policy.pt'}, 'guidance'),
])
def test_the_system_rejects_impossible_values_naming_the_field(data, message):
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        SYSTEM.validate(campaign(**data))


def test_run_seeds_are_the_seed_sequence_children_and_draws_repeat():
    children = np.random.SeedSequence(42).spawn(5)
    assert [run_seed(42, i) for i in range(5)] == [
        int(c.generate_state(1, np.uint64)[0] >> np.uint64(1)) for c in children]
    assert len({run_seed(42, i) for i in range(100)}) == 100
    spec = campaign(distributions={'omega_err_deg': {'dist': 'normal', 'mean': 0, 'sigma': 1}})
    assert draw(spec, 7) == draw(spec, 7) != draw(spec, 8)
    assert run_spec(spec, 3) == run_spec(spec, 3)


def test_the_default_draw_is_paper_000s_and_the_file_wins_over_it():
    spec = run_spec(campaign(fixed={'duration': 60.0}), 4)
    expected = sample_scenario(spec.rng(1), Randomisation(), MotionSyncScenario(duration=60.0))
    assert scenario_of(spec) == expected
    pinned = run_spec(campaign(fixed={'omega_trg_deg': 2.5}, distributions={
        'omega_err_deg': {'dist': 'uniform', 'low': 0.1, 'high': 0.2}}), 4)
    scenario = scenario_of(pinned)
    assert scenario.omega_trg_deg == 2.5
    assert scenario.omega_err_deg == pinned.sampled['omega_err_deg']
    assert 0.1 <= scenario.omega_err_deg <= 0.2
    assert scenario.joint_offsets_deg == expected.joint_offsets_deg   # the rest still drawn


def test_every_shipped_scenario_loads_and_the_joint_failure_one_locks_a_joint():
    names = ('motion_sync', 'motion_sync_omega_err', 'motion_sync_target_radius',
             'joint_failure')
    assert set(names) <= set(shipped_scenarios())
    for name in names:
        assert load_campaign(name).system == 'motion_sync'
    failure = load_campaign('joint_failure', values={'locks': [{'joint': 3}]})
    assert scenario_of(run_spec(failure, 0)).locks[0].joint == 3
    radius = scenario_of(run_spec(load_campaign('motion_sync_target_radius'), 0)).target.radius
    assert 0.5 <= radius <= 1.5 and radius != 1.0


def test_an_unknown_or_uninstalled_system_is_named(monkeypatch):
    with pytest.raises(ValueError, match="system: unknown system 'nope'"):
        get_system('nope')
    stale = EntryPoint('elsewhere', 'no_such_package.campaign:SYSTEM', GROUP)  # metadata only
    monkeypatch.setitem(installed(), 'elsewhere', stale)
    with pytest.raises(ValueError, match="system: 'elsewhere' needs the no_such_package package"):
        get_system('elsewhere')
    assert get_system('motion_sync') is SYSTEM


def test_a_random_failure_time_draws_the_lock_time_and_keeps_the_paper_draw():
    """``locks.0.time`` names the fixed lock's time (issue 14's mid-episode failure): drawn per
    run in its range, and every other value is the draw of the same seed without it."""
    random_time = load_campaign('joint_failure_random_time')
    at_start = load_campaign('joint_failure')
    times = []
    for index in range(20):
        timed = scenario_of(run_spec(random_time, index))
        plain = scenario_of(run_spec(at_start, index))
        (lock,) = timed.locks
        assert lock.joint == 1 and 0.0 <= lock.time <= 210.0
        times.append(lock.time)
        assert timed.grasp_point == plain.grasp_point
        assert timed.joint_offsets_deg == plain.joint_offsets_deg
    assert max(times) - min(times) > 100.0
    SYSTEM.validate(random_time)


@pytest.mark.parametrize('name, message', [
    ('locks.1.time', 'distributions.locks.1.time: locks is a fixed list of 1 items'),
    ('locks.first.time', "'first' is not the index of one"),
    ('locks.0', 'distributions.locks.0: locks is a list: name one of its items'),
])
def test_a_distribution_into_a_fixed_list_names_an_item_of_it(name, message):
    bad = campaign(fixed={'locks': [{'joint': 1, 'time': 0.0}]},
                   distributions={name: {'dist': 'uniform', 'low': 0.0, 'high': 1.0}})
    with pytest.raises(ValueError, match=message.replace('.', r'\.')):
        SYSTEM.validate(bad)
