"""NavNoiseConfig: validation naming the field, YAML files through from_dict."""

from pathlib import Path

import pytest
import yaml
from navigation.core.measurement import (
    CHANNELS,
    AttitudeNoise,
    ChannelNoise,
    NavNoiseConfig,
    delay_ticks,
    load_config,
)
from spacegnc_util.core.dataclass_io import from_dict, to_dict

CONFIG = Path(__file__).resolve().parents[2] / 'config'


@pytest.mark.parametrize(('kwargs', 'field'), [
    ({'sigma': -0.1}, 'sigma'),
    ({'sigma': float('nan')}, 'sigma'),
    ({'bias_sigma': -1.0}, 'bias_sigma'),
    ({'quantization': float('inf')}, 'quantization'),
    ({'delay': -0.2}, 'delay'),
    ({'dropout': 1.0}, 'dropout'),
    ({'dropout': -0.01}, 'dropout'),
    ({'dropout': float('nan')}, 'dropout'),
])
def test_channel_noise_rejects_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=f'^{field}: '):
        ChannelNoise(**kwargs)


@pytest.mark.parametrize(('kwargs', 'field'), [
    ({'sigma': -0.1}, 'sigma'), ({'bias_sigma': -1.0}, 'bias_sigma'),
    ({'delay': float('nan')}, 'delay'), ({'dropout': 1.5}, 'dropout')])
def test_attitude_noise_rejects_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=f'^{field}: '):
        AttitudeNoise(**kwargs)


@pytest.mark.parametrize('field', ['servicer_period', 'target_period'])
def test_periods_must_be_positive(field):
    with pytest.raises(ValueError, match=f'^{field}: '):
        NavNoiseConfig(**{field: 0.0})


def test_defaults_are_perfect_navigation():
    cfg = NavNoiseConfig()
    assert cfg.is_zero
    assert len(CHANNELS) == 12 and 'servicer_period' not in CHANNELS
    assert all(getattr(cfg, name).variance == 0.0 for name in CHANNELS)
    assert not NavNoiseConfig(goal_attitude=AttitudeNoise(dropout=0.1)).is_zero


def test_from_dict_of_a_yaml_document():
    text = """
    servicer_period: 0.02
    joint_position: {sigma: 0.001, quantization: 0.0001}
    base_attitude: {sigma: 0.002, bias_sigma: 1.0e-4, delay: 0.04, dropout: 0.01}
    target_linear_velocity: {sigma: 0.005, delay: 0.2}
    """
    cfg = from_dict(NavNoiseConfig, yaml.safe_load(text))
    assert cfg.servicer_period == 0.02 and cfg.target_period == 0.1
    assert cfg.joint_position == ChannelNoise(sigma=0.001, quantization=0.0001)
    assert cfg.base_attitude == AttitudeNoise(sigma=0.002, bias_sigma=1e-4, delay=0.04,
                                              dropout=0.01)
    assert cfg.goal_position == ChannelNoise()
    assert from_dict(NavNoiseConfig, to_dict(cfg)) == cfg


@pytest.mark.parametrize(('data', 'message'), [
    ({'base_position': {'dropout': 1.5}}, r'NavNoiseConfig\.base_position: dropout: '),
    ({'base_postion': {}}, r'NavNoiseConfig\.base_postion: unknown key'),
    ({'goal_attitude': {'quantization': 0.1}}, r'NavNoiseConfig\.goal_attitude\.quantization: '
                                               'unknown key'),
    ({'joint_velocity': {'sigma': 'big'}}, r'NavNoiseConfig\.joint_velocity\.sigma: expected a '
                                           'number'),
    ({'target_period': -1}, r'NavNoiseConfig: target_period: '),
])
def test_from_dict_errors_name_the_field(data, message):
    with pytest.raises(ValueError, match=message):
        from_dict(NavNoiseConfig, data)


def test_load_config_files(tmp_path):
    assert load_config('') == NavNoiseConfig()
    paper = load_config(CONFIG / 'noise' / 'paper004_table_x.yaml')
    assert paper.target_position == ChannelNoise(sigma=0.02, bias_sigma=0.0004,
                                                 quantization=0.01, delay=0.2, dropout=0.0001)
    assert delay_ticks(paper.target_position.delay, paper.target_period) == 2
    empty = tmp_path / 'empty.yaml'
    empty.write_text('')
    assert load_config(empty) == NavNoiseConfig()
    bad = tmp_path / 'bad.yaml'
    bad.write_text('base_position: {sigma: -1}\n')
    with pytest.raises(ValueError, match=r'bad\.yaml\.base_position: sigma: '):
        load_config(bad)
    with pytest.raises(ValueError, match='config_file: cannot read'):
        load_config(tmp_path / 'missing.yaml')
