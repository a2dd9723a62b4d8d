"""Policies out to ONNX and SB3 and in from SB3: the same actions on every side, and a
misfit or damaged file named."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from drl_guidance.core.observation import OBSERVATION_SIZE
from drl_guidance.core.onnx_policy import load_onnx_policy
from drl_guidance.core.policy import SHIPPED_POLICY, load_policy
from drl_guidance.core.selection import build_guidance, select_guidance
from drl_guidance.interop import (
    _spaces_env,
    check_observations,
    export_onnx,
    export_sb3,
    import_sb3,
)
from episode_loop.core.run import run_episode
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup

#: Observations none of the checks inside the exports used.
FRESH = np.random.default_rng(7).standard_normal((64, OBSERVATION_SIZE)).astype(np.float32)
MODEL = episode_setup(MotionSyncScenario()).guidance.model


@pytest.fixture(scope='module')
def onnx_file(tmp_path_factory):
    path = tmp_path_factory.mktemp('onnx') / 'ppo.onnx'
    export_onnx(load_policy(SHIPPED_POLICY), path)
    return path


def test_onnxruntime_acts_as_torch_to_1e_6(onnx_file):
    torch_policy, onnx_policy = load_policy(SHIPPED_POLICY), load_onnx_policy(onnx_file)
    assert onnx_policy.meta['source_digest'] == torch_policy.meta['digest']
    for obs in FRESH:
        np.testing.assert_allclose(onnx_policy.act(obs), torch_policy.act(obs), rtol=0,
                                   atol=1e-6)


def test_the_onnx_policy_closes_the_torch_policys_episode(onnx_file):
    setup = episode_setup(MotionSyncScenario(duration=15.0))
    results = [run_episode(setup, build_guidance(select_guidance(setup.guidance, name)))
               for name in ('ppo', str(onnx_file))]
    torch_run, onnx_run = results
    assert onnx_run.verdict == torch_run.verdict
    for series in ('t', 'along', 'across', 'attitude'):
        np.testing.assert_allclose(getattr(onnx_run, series), getattr(torch_run, series),
                                   rtol=0, atol=1e-6, err_msg=series)


def test_a_damaged_or_foreign_onnx_file_is_refused_by_name(onnx_file, tmp_path):
    data = bytearray(onnx_file.read_bytes())
    data[len(data) // 2] ^= 0x01                      # inside the weights
    damaged = tmp_path / 'damaged.onnx'
    damaged.write_bytes(bytes(data))
    with pytest.raises(ValueError, match=f'policy_file {damaged}: .*(digest|not an ONNX)'):
        load_onnx_policy(damaged)
    import onnx

    plain = onnx.load_model(str(onnx_file))
    del plain.metadata_props[:]
    foreign = tmp_path / 'foreign.onnx'
    onnx.save_model(plain, str(foreign))
    with pytest.raises(ValueError, match='spacegnc.format'):
        select_guidance(episode_setup(MotionSyncScenario()).guidance, str(foreign))


def test_the_sb3_export_loads_with_ppo_load_and_predicts_the_same(tmp_path):
    from stable_baselines3 import PPO

    export_sb3(load_policy(SHIPPED_POLICY), tmp_path / 'ppo.zip')
    model = PPO.load(tmp_path / 'ppo.zip', device='cpu')
    policy = load_policy(SHIPPED_POLICY)
    for obs in FRESH:
        np.testing.assert_allclose(model.predict(obs, deterministic=True)[0], policy.act(obs),
                                   rtol=0, atol=1e-6)


OFF_POLICY = ('SAC', 'TD3', 'DDPG')


def _sb3_model(algorithm: str, observation_size: int = OBSERVATION_SIZE, action_size: int = 7):
    import stable_baselines3 as sb3

    torch.manual_seed(0)
    env = _spaces_env(observation_size, action_size)
    kwargs = {'net_arch': [16, 8]} if algorithm != 'PPO' else {
        'net_arch': {'pi': [16, 8], 'vf': [4]}, 'activation_fn': torch.nn.ReLU}
    return getattr(sb3, algorithm)('MlpPolicy', env, device='cpu', seed=0, policy_kwargs=kwargs,
                                   **({'learning_starts': 0} if algorithm in OFF_POLICY else {}))


@pytest.mark.parametrize('algorithm', ['PPO', 'A2C', 'SAC', 'TD3', 'DDPG'])
def test_an_sb3_actor_of_any_algorithm_imports_with_its_actions(algorithm, tmp_path):
    model = _sb3_model(algorithm)
    with torch.no_grad():                        # weights off their init, biases included
        for p in model.policy.parameters():
            p.add_(0.3 * torch.randn_like(p))
    model.save(tmp_path / 'model.zip')
    out = tmp_path / 'imported.pt'
    import_sb3(tmp_path / 'model.zip', out, MODEL, 'motion_sync')
    policy = load_policy(out)
    for obs in FRESH:
        np.testing.assert_allclose(policy.act(obs), model.predict(obs, deterministic=True)[0],
                                   rtol=0, atol=1e-6)
    assert policy.meta['output'] == ('linear' if algorithm in ('PPO', 'A2C') else 'tanh')
    select_guidance(episode_setup(MotionSyncScenario()).guidance, str(out))   # fits the task
    if algorithm in OFF_POLICY:
        with pytest.raises(ValueError, match="meta.output is 'tanh'"):
            export_sb3(policy, tmp_path / 'ppo.zip')


@pytest.mark.parametrize('sizes, field', [((10, 7), 'observation_space'),
                                          ((OBSERVATION_SIZE, 3), 'action_space')])
def test_an_sb3_model_of_other_sizes_is_refused_naming_the_space(sizes, field, tmp_path):
    _sb3_model('PPO', *sizes).save(tmp_path / 'model.zip')
    with pytest.raises(ValueError, match=f'{field} .* does not fit the motion_sync'):
        import_sb3(tmp_path / 'model.zip', tmp_path / 'out.pt', MODEL, 'motion_sync')
    assert not (tmp_path / 'out.pt').exists()


def test_export_checks_on_observations_past_the_clip():
    obs = check_observations(OBSERVATION_SIZE)
    actions = np.stack([load_policy(SHIPPED_POLICY).act(o) for o in obs])
    assert np.any(np.abs(actions) == 1.0) and np.any(np.abs(actions) < 1.0)


def test_an_export_beyond_its_tolerance_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match='onnxruntime differs from torch by .* > 1e-09'):
        export_onnx(load_policy(SHIPPED_POLICY), tmp_path / 'p.onnx', atol=1e-9)
    assert list(tmp_path.iterdir()) == []
