"""The Gymnasium environment MotionSync-v0: API, seeding, options, termination."""

import warnings
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from drl_guidance.env import ENV_ID, MotionSyncEnv
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from gymnasium.utils.env_checker import check_env

#: Joints that straighten the arm (every joint at 0): the GJM loses rank.
STRAIGHT_ARM_OFFSETS_DEG = (0.0, -285.0, 0.0, -210.0, 0.0, -75.0, 0.0)


def at_goal() -> MotionSyncScenario:
    """The default scenario with the target moved so that the ee starts on the goal."""
    scenario = MotionSyncScenario(duration=3.0)
    sim = EpisodeSim(episode_setup(scenario))
    ee = sim.plant.servicer.ee_placement(sim.plant.q)
    along = float(sim.goal().translation[0] - ee.translation[0])
    return replace(scenario, target_distance=scenario.target_distance - along)


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    for action in actions:
        obs, reward, *_ = env.step(action)
        trace.extend((obs, np.float32(reward)))
    return trace


def test_passes_the_gymnasium_env_checker():
    with warnings.catch_warnings():
        warnings.filterwarnings('ignore', message='.*infinity.*')   # unbounded errors, by design
        env = gym.make(ENV_ID, duration=3.0)
        check_env(env.unwrapped)
    env.close()


def test_is_registered():
    env = gym.make(ENV_ID, duration=0.9)
    assert env.spec.id == 'MotionSync-v0'
    assert isinstance(env.unwrapped, MotionSyncEnv)
    assert env.observation_space.shape == (33,) and env.action_space.shape == (7,)
    env.close()


def test_same_seed_same_episode_other_seed_other_episode():
    env = MotionSyncEnv(duration=3.0)
    actions = [np.full(7, 0.5, dtype=np.float32), -np.ones(7, dtype=np.float32),
               np.linspace(-1, 1, 7, dtype=np.float32)]
    first, again = rollout(env, 7, actions), rollout(env, 7, actions)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(rollout(env, 8, actions)[0], first[0])


def test_a_pinned_scenario_is_used_as_is_and_actions_are_scaled():
    env = MotionSyncEnv(duration=3.0, max_joint_rate=0.03)
    scenario = MotionSyncScenario(omega_trg_deg=2.0, grasp_point=(0.1, -0.2), duration=1.5)
    env.reset(seed=0, options={'scenario': scenario})
    assert env.scenario is scenario
    _, _, _, _, info = env.step(np.ones(7, dtype=np.float32))
    np.testing.assert_allclose(env.sim.last_rates, 0.03)
    assert info['t'] == pytest.approx(0.3)
    with pytest.raises(TypeError, match='scenario'):
        env.reset(options={'scenario': 'nominal'})


def test_zero_rates_at_the_goal_stay_inside_and_earn_the_bonus():
    env = MotionSyncEnv()
    _, info = env.reset(options={'scenario': at_goal()})
    assert info['inside']
    truncated = False
    while not truncated:
        _, reward, terminated, truncated, info = env.step(np.zeros(7, dtype=np.float32))
        assert info['inside'] and not terminated
        assert info['reward_terms']['inside_bonus'] == 0.01
        assert info['reward_terms']['time_penalty'] == 0.0
        assert reward == pytest.approx(0.01, abs=1e-3)
    assert info['t'] == pytest.approx(3.0)


def test_singular_arm_terminates_at_once_the_time_limit_truncates():
    env = MotionSyncEnv()
    singular = MotionSyncScenario(joint_offsets_deg=STRAIGHT_ARM_OFFSETS_DEG, duration=3.0)
    env.reset(options={'scenario': singular})
    _, _, terminated, truncated, info = env.step(np.zeros(7, dtype=np.float32))
    assert terminated and not truncated
    assert info['min_singular_value'] < singular.min_singular_value

    env.reset(options={'scenario': MotionSyncScenario(duration=0.9)})
    flags = [env.step(np.zeros(7, dtype=np.float32))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
