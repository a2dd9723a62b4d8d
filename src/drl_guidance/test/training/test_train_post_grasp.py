"""spacegnc train post_grasp on a tiny budget: PostGrasp-v0 on case 1, its policy, provenance."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import yaml
from drl_guidance.core.policy import load_policy
from drl_guidance.env import POST_GRASP_ENV_ID, PostGraspEnv
from drl_guidance.training.command import default_config, load_config
from drl_guidance.training.config import ImitationConfig, PostGraspTrainConfig, PpoConfig
from drl_guidance.training.policy_change import policy_change
from drl_guidance.training.run import train
from episode_loop.tasks.post_grasp import PostGraspScenario

TINY = PostGraspTrainConfig(
    steps=128, n_envs=1, episode_duration=6.0, checkpoint_every=64,
    ppo=PpoConfig(n_steps=64, batch_size=32, n_epochs=1, hidden=(16, 16)),
    imitation=ImitationConfig(rounds=1, episodes_per_round=1, epochs=1))


def test_the_environment_steps_the_post_grasp_task():
    env = gym.make(POST_GRASP_ENV_ID, duration=3.0)
    obs, info = env.reset(seed=4)
    assert isinstance(env.unwrapped, PostGraspEnv)
    assert isinstance(env.unwrapped.scenario, PostGraspScenario)
    assert obs.shape == (33,) and env.action_space.shape == (7,)
    assert env.unwrapped.sim.setup.plant.config.servicer.payload.kind == 'rigid'
    assert env.unwrapped.servicer.config.payload.kind == 'none'    # guidance's model: no target
    steps = 0
    truncated = False
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(np.zeros(7, dtype=np.float32))
        assert set(info['reward_terms']) == {'potential', 'inside_bonus', 'time_penalty'}
        steps += 1
    assert steps == 10 and not terminated


def test_a_tiny_run_leaves_a_policy_with_its_provenance(tmp_path):
    out = tmp_path / 'run'
    policy = load_policy(train(TINY, out))
    assert policy.meta['trained_by'] == 'spacegnc train post_grasp'
    assert policy.meta['seed'] == 0 and policy.meta['ppo_timesteps'] == 128
    provenance = yaml.safe_load((out / 'policy.yaml').read_text())
    assert provenance['config']['randomisation']['mass'] is None        # case 1 only
    assert (out / 'training_curve.png').is_file()
    change = policy_change(out, episodes=1, duration=6.0)
    assert change['states'] == 20                                       # 6 s of 0.3 s steps
    assert 0.0 < change['weights_relative_change'] < 1.0                # PPO moved it, a little
    assert 0.0 < change['action_change_rms'] <= change['action_change_max']


def test_the_shipped_config_is_paper_001s_case_1_with_the_papers_networks():
    assert default_config('post_grasp').is_file()
    config = load_config(None, 'post_grasp')
    assert isinstance(config, PostGraspTrainConfig) and config.task == 'post_grasp'
    assert config.ppo.hidden == (300, 300, 300) and config.ppo.gamma == 0.95
    assert config.randomisation.mass is None and config.randomisation.residual_spin_deg == 0.0
