"""Policy files: round trip, every kind of bad file named, and the same actions in and out of
the Gymnasium env."""

from __future__ import annotations

import pickle
from dataclasses import replace

import numpy as np
import pytest
import torch
from drl_guidance.core.observation import MAX_JOINT_RATE, OBSERVATION_SIZE
from drl_guidance.core.policy import (
    SHIPPED_POLICIES,
    SHIPPED_POLICY,
    ActorNetwork,
    load_policy,
    policy_digest,
    save_policy,
)
from drl_guidance.core.selection import build_guidance, select_guidance
from drl_guidance.env import MotionSyncEnv, PostGraspEnv
from episode_loop.core.episode_setup import GuidanceSetup
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks import post_grasp
from episode_loop.tasks.motion_sync import MotionSyncScenario

META = {'observation_size': OBSERVATION_SIZE, 'action_size': 7, 'hidden': [16, 16],
        'activation': 'tanh', 'max_joint_rate': MAX_JOINT_RATE}


def _actor(seed: int = 0) -> ActorNetwork:
    torch.manual_seed(seed)
    return ActorNetwork(OBSERVATION_SIZE, 7, [16, 16])


@pytest.fixture
def policy_file(tmp_path):
    return save_policy(tmp_path / 'p.pt', _actor().state_dict(), {**META, 'seed': 3})


def test_round_trip_keeps_weights_and_metadata(policy_file):
    policy = load_policy(policy_file)
    assert policy.meta['seed'] == 3
    reference = _actor()
    for key, value in reference.state_dict().items():
        assert torch.equal(policy.actor.state_dict()[key], value)
    obs = np.linspace(-1, 1, OBSERVATION_SIZE).astype(np.float32)
    expected = np.clip(reference(torch.as_tensor(obs)[None])[0].detach().numpy(), -1, 1)
    np.testing.assert_array_equal(policy.act(obs), expected.astype(np.float64))


def _write(path, data):
    torch.save(data, path)
    return path


def _sealed(meta, actor):
    """A policy file's data with the digest of ``meta`` and ``actor`` (what save_policy writes,
    without its checks)."""
    return {'format': 'spacegnc-policy/1', 'meta': {**meta, 'digest': policy_digest(meta, actor)},
            'actor': actor}


class _Code:
    """Not plain data: a weights-only load must refuse to run it."""


@pytest.mark.parametrize(('make', 'message'), [
    (lambda p: p / 'absent.pt', 'no such file'),
    (lambda p: (p / 'text.pt').write_text('not a policy') and p / 'text.pt',
     'not a weights-only torch file'),
    (lambda p: _write(p / 'code.pt', {'format': 'spacegnc-policy/1', 'x': _Code()}),
     'not a weights-only torch file'),
    (lambda p: _write(p / 'fmt.pt', {'format': 'other', 'meta': META, 'actor': {}}),
     "format is not 'spacegnc-policy/1'"),
    (lambda p: _write(p / 'nometa.pt', _sealed({k: v for k, v in META.items()
                                                if k != 'hidden'}, _actor().state_dict())),
     'meta.hidden is missing'),
    (lambda p: _write(p / 'obs.pt', _sealed({**META, 'observation_size': 26},
                                            _actor().state_dict())),
     'meta.observation_size is 26'),
    (lambda p: _write(p / 'shape.pt', _sealed({**META, 'hidden': [32, 16]},
                                              _actor().state_dict())),
     'actor weights do not fit meta.hidden'),
    (lambda p: _write(p / 'nan.pt', _sealed(META, {k: v * float('nan')
                                                   for k, v in _actor().state_dict().items()})),
     'NaN or Inf'),
    # Hostile metadata: each refused at load, before any network is built from it.
    (lambda p: _write(p / 'legacy.pt', {'format': 'spacegnc-policy/1', 'meta': META,
                                        'actor': _actor().state_dict()}),
     'meta.digest is missing'),
    (lambda p: _write(p / 'inf.pt', _sealed({**META, 'max_joint_rate': float('inf')},
                                            _actor().state_dict())),
     'meta.max_joint_rate must be a finite number > 0'),
    (lambda p: _write(p / 'wide.pt', _sealed({**META, 'hidden': [10**9]},
                                             _actor().state_dict())),
     'meta.hidden must list layer widths'),
    (lambda p: _write(p / 'layout.pt', _sealed({**META, 'observation_layout': ['a', 'b']},
                                               _actor().state_dict())),
     'meta.observation_layout is'),
    (lambda p: _write(p / 'edited.pt', {**_sealed(META, _actor().state_dict()),
                                        'meta': {**_sealed(META, _actor().state_dict())['meta'],
                                                 'max_joint_rate': 0.05}}),
     'meta.digest does not match'),
])
def test_a_bad_policy_file_is_one_error_naming_what_is_wrong(tmp_path, make, message):
    path = make(tmp_path)
    with pytest.raises(ValueError, match='policy_file') as error:
        load_policy(path)
    assert message in str(error.value)


def test_a_file_with_bytes_flipped_in_its_weights_is_refused_by_its_digest(policy_file):
    """2 000 bytes with a bit flipped, inside the first layer's weights: the zip still opens and
    torch loads finite, different weights; the digest does not match."""
    data = bytearray(policy_file.read_bytes())
    weights = _actor().state_dict()['policy_net.0.weight'].numpy().tobytes()
    start = data.find(weights[:64])
    assert start > 0 and len(weights) > 2000
    for i in range(start + 100, start + 2100):
        data[i] ^= 0x01
    policy_file.write_bytes(bytes(data))
    flipped = torch.load(policy_file, weights_only=True)['actor']['policy_net.0.weight']
    assert torch.isfinite(flipped).all()
    assert not torch.equal(flipped, _actor().policy_net[0].weight)
    with pytest.raises(ValueError, match='meta.digest does not match'):
        load_policy(policy_file)


def test_the_shipped_policy_carries_its_digest():
    policy = load_policy(SHIPPED_POLICY)
    assert policy.meta['digest'].startswith('sha256:')
    assert policy.meta['digest'] == policy_digest(policy.meta, policy.actor.state_dict())


@pytest.mark.parametrize(('meta', 'actions', 'message'), [
    ({'action_size': 3}, 3, 'meta.action_size is 3, the arm has 7 joints'),
    ({'max_joint_rate': 0.5}, 7, "exceeds the arm's joint velocity limit 0.2 rad/s"),
])
def test_a_policy_that_does_not_fit_the_arm_is_refused_when_selected(tmp_path, meta, actions,
                                                                      message):
    torch.manual_seed(0)
    actor = ActorNetwork(OBSERVATION_SIZE, actions, [16, 16]).state_dict()
    path = save_policy(tmp_path / 'misfit.pt', actor, {**META, **meta})
    with pytest.raises(ValueError, match=message):
        select_guidance(GuidanceSetup(), str(path))


def test_pickled_code_never_runs(tmp_path):
    path = tmp_path / 'evil.pt'
    path.write_bytes(pickle.dumps(_Code()))
    with pytest.raises(ValueError, match='not a weights-only torch file'):
        load_policy(path)


def test_select_guidance_names_classical_a_file_and_fails_early(policy_file, tmp_path):
    setup = GuidanceSetup()
    assert select_guidance(setup, 'classical').kind == 'dls'
    chosen = select_guidance(setup, str(policy_file))
    assert (chosen.kind, chosen.policy_file) == ('policy', str(policy_file))
    with pytest.raises(ValueError, match='no such file'):
        select_guidance(setup, str(tmp_path / 'missing.pt'))
    with pytest.raises(ValueError, match='policy_file'):
        GuidanceSetup(kind='policy')


def test_ppo_names_the_policy_shipped_for_the_episodes_task():
    for task, path in SHIPPED_POLICIES.items():
        assert select_guidance(GuidanceSetup(task=task), 'ppo').policy_file == str(path)
        assert load_policy(path).meta['trained_by'] == f'spacegnc train {task}'
    with pytest.raises(ValueError, match="no policy is shipped for the task 'capture'"):
        select_guidance(GuidanceSetup(task='capture'), 'ppo')


def _motion_sync_scenario() -> MotionSyncScenario:
    return replace(MotionSyncScenario(omega_trg_deg=2.0, base_offset=(0.1, -0.05, 0.02),
                                      joint_offsets_deg=(5, -4, 3, 2, -6, 1, 4)), duration=3.0)


def _post_grasp_scenario() -> post_grasp.PostGraspScenario:
    """A heavy target, so that the set-point anti-windup around the policy has work to do."""
    return replace(post_grasp.TASK.sample(np.random.default_rng(5),
                                          post_grasp.Randomisation(mass=(150.0, 200.0)),
                                          post_grasp.PostGraspScenario()), duration=3.0)


@pytest.mark.parametrize('env_type, make_scenario', [(MotionSyncEnv, _motion_sync_scenario),
                                                     (PostGraspEnv, _post_grasp_scenario)])
def test_policy_guidance_acts_as_the_env_does_with_the_mean_action(tmp_path, env_type,
                                                                   make_scenario):
    """The deployed callable and the training env see the same observations and command the
    same rates (post-grasp: through the same set-point anti-windup), so an in-process episode
    with the policy is the env's episode."""
    scenario = make_scenario()
    policy_file = save_policy(tmp_path / 'p.pt', _actor().state_dict(),
                              {**META, 'trained_by': f'spacegnc train {env_type.task.name}'})
    policy = load_policy(policy_file)
    env = env_type()
    obs, _ = env.reset(options={'scenario': scenario})
    env_errors = []
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy.act(obs).astype(np.float32))
        env_errors.append(info['errors'])
        done = terminated or truncated
    sim = EpisodeSim(env.task.setup(scenario))
    assert (sim.setup.guidance.setpoint_leak > 0.0) == (env_type is PostGraspEnv)
    guidance = build_guidance(select_guidance(sim.setup.guidance, str(policy_file)))
    errors = []
    while not sim.done:
        errors.append(sim.step(guidance(sim.nav_state()))[-1][1])
    assert len(errors) == len(env_errors) == 10
    for a, b in zip(errors, env_errors, strict=True):
        np.testing.assert_allclose(np.array(a), np.array(b), rtol=0, atol=1e-12)
