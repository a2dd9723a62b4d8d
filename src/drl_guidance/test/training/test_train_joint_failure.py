"""spacegnc train joint_failure on a tiny budget: from the shipped policy, failures drawn, the
failed-joint one-hot in the observation; the widened actor starts as the policy it came from."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch
from drl_guidance.core.failure import FailureDraw
from drl_guidance.core.observation import build_observation
from drl_guidance.core.policy import SHIPPED_POLICY, PolicyGuidance, load_policy
from drl_guidance.env import MotionSyncEnv
from drl_guidance.training.command import load_config
from drl_guidance.training.config import PpoConfig, TrainConfig
from drl_guidance.training.run import init_from_policy, make_venv, new_model, train
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from space_manipulator_dynamics.core.plant import JointLock

TINY = TrainConfig(
    steps=128, n_envs=1, episode_duration=6.0, checkpoint_every=64,
    ppo=PpoConfig(n_steps=64, batch_size=32, n_epochs=1),
    failure=FailureDraw(chance=0.5, observe=True), init_policy='ppo')


def test_failures_are_drawn_with_their_chance_on_their_joints():
    rng = np.random.default_rng(0)
    draw = FailureDraw(chance=0.5, joints=(1, 5, 6, 7), latest=100.0)
    locks = [draw.draw(rng) for _ in range(2000)]
    failed = [lock[0] for lock in locks if lock]
    assert abs(len(failed) / 2000 - 0.5) < 0.05
    assert {lock.joint for lock in failed} == {1, 5, 6, 7}
    assert 0.0 <= min(lock.time for lock in failed) and max(lock.time for lock in failed) <= 100
    with pytest.raises(ValueError, match='failure.joints'):
        FailureDraw(joints=(0,))
    with pytest.raises(ValueError, match='failure.chance'):
        FailureDraw(chance=1.5)


def test_the_observation_carries_the_one_hot_of_the_locked_joint():
    sim = EpisodeSim(episode_setup(MotionSyncScenario(locks=(JointLock(4),))))
    nav = sim.nav_state()
    servicer = sim.plant.servicer
    plain = build_observation(nav, servicer, np.zeros(7))
    aware = build_observation(nav, servicer, np.zeros(7), failure_context=True)
    assert plain.shape == (33,) and aware.shape == (40,)
    np.testing.assert_array_equal(aware[:33], plain)
    np.testing.assert_array_equal(aware[33:], [0, 0, 0, 1, 0, 0, 0])


def test_the_widened_actor_starts_as_the_shipped_policy(tmp_path):
    venv = make_venv(TINY)
    try:
        model = new_model(TINY, venv)
        init_from_policy(model, 'ppo')
        obs = np.random.default_rng(1).normal(size=(5, 40)).astype(np.float32)
        with torch.no_grad():
            widened = model.policy.get_distribution(torch.as_tensor(obs)).distribution.mean
            shipped = load_policy(SHIPPED_POLICY).actor(torch.as_tensor(obs[:, :33]))
        torch.testing.assert_close(widened, shipped, rtol=0, atol=1e-6)
    finally:
        venv.close()


def test_a_tiny_run_ships_a_failure_aware_policy_with_provenance(tmp_path):
    policy = load_policy(train(TINY, tmp_path / 'run'))
    assert policy.meta['observation_size'] == 40 and policy.failure_context
    assert policy.meta['observation_layout'][-1] == 'failed_joint'
    assert policy.meta['trained_by'] == 'spacegnc train joint_failure'
    assert policy.meta['init_policy_digest'] == load_policy(SHIPPED_POLICY).meta['digest']
    guidance = PolicyGuidance(policy, MotionSyncScenario().ctc.model)
    assert guidance.uses_health
    env = MotionSyncEnv(duration=3.0, failure=TINY.failure)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (40,)


def test_the_shipped_config_fine_tunes_the_shipped_policy_under_paper_002_failures():
    config = load_config(None, 'joint_failure')
    assert config.init_policy == 'ppo' and config.imitation.rounds == 0
    assert config.failure == FailureDraw(chance=0.5, joints=(1, 2, 3, 4, 5, 6, 7), observe=True)
    assert replace(config, failure=TINY.failure).draws_failures
