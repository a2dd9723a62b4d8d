"""The episode file: a scenario resolved into node sections, round-tripped through plain data."""

import numpy as np
import pytest
import yaml
from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import (
    MotionSyncScenario,
    episode_setup,
    sample_scenario,
)
from space_manipulator_dynamics.core.config import PayloadConfig, ServicerConfig
from spacegnc_util.core.dataclass_io import from_dict, to_dict


def test_episode_setup_round_trips_through_yaml_exactly():
    setup = episode_setup(sample_scenario(np.random.default_rng(3)))
    text = yaml.safe_dump(to_dict(setup))
    again = from_dict(EpisodeSetup, yaml.safe_load(text))
    assert again == setup                       # floats survive YAML bit for bit (repr)
    assert again.plant.q0 == setup.plant.q0


def test_the_simulation_starts_from_its_setup():
    scenario = sample_scenario(np.random.default_rng(4))
    sim = EpisodeSim(episode_setup(scenario))
    np.testing.assert_array_equal(sim.plant.q, sim.setup.plant.q0)
    np.testing.assert_array_equal(sim.plant.v, sim.setup.plant.v0)
    assert sim.setup.plant.v0[3] == pytest.approx(np.deg2rad(scenario.omega_trg_deg))


@pytest.mark.parametrize('patch, message', [
    ({'plant': {'dt': 0.01}}, r'EpisodeSetup.plant.dt: unknown key'),
    ({'target': {'standoff': 'far'}}, r'EpisodeSetup.target.standoff: expected a number'),
    ({'plant': {'config': {'servicer': {'payload': {'mass': -3.0}}}}},
     r'EpisodeSetup.plant.config.servicer.payload: payload.mass: must be a positive'),
    ({'controller': {'base_position': [0.0, 1.0]}},
     r'EpisodeSetup.controller.base_position: expected 3 values'),
    ({'guidance': {'kind': 'magic'}}, r'EpisodeSetup.guidance: kind: must be one of dls'),
])
def test_a_bad_episode_file_names_the_field(patch, message):
    with pytest.raises(ValueError, match=message):
        from_dict(EpisodeSetup, patch)


@pytest.mark.parametrize(('changes', 'field'), [
    ({'duration': 25.0}, 'duration'),
    ({'guidance_period': 0.25}, 'guidance_period'),
    ({'monitor_rate_hz': 30.0}, 'monitor_rate_hz'),
])
def test_a_scenario_whose_periods_do_not_line_up_names_the_field(changes, field):
    """The graph stops at the duration and the in-process runner at a guidance step."""
    with pytest.raises(ValueError, match=f'^{field}:'):
        MotionSyncScenario(**changes)


def test_a_ball_jointed_payload_is_refused_on_motion_sync_naming_the_field():
    """Only post_grasp judges a ball-jointed payload: here it failed deep in the plant, naming
    a field (``v``) the user never set."""
    spherical = ServicerConfig(payload=PayloadConfig(kind='spherical', mass=20.0))
    with pytest.raises(ValueError, match='^servicer.payload.kind:'):
        MotionSyncScenario(servicer=spherical)
