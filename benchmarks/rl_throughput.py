"""Throughput of learning and acting: environment steps, PPO training steps, policy inference.

Prints medians over ``--repeats``:
- MotionSync-v0 steps per second, one environment in process (one step = 0.3 s = 30 ticks),
  and a step's cost over that of its 30 control ticks (timed inside the same steps): what the
  observation, reward, monitor samples and GJM add to the simulation; the same for the
  post-grasp task's environment;
- the same with ``--n-envs`` environments in subprocesses (SB3 SubprocVecEnv: all cores);
- PPO training steps per second (roll-outs and updates, the shipped config's settings: the
  papers' 3 x 300 actor and critic), beside the environments' own rate and beside the learner
  alone (the same PPO on a stand-in environment that costs nothing to step);
- the learned guidance's latency per call (observation + 3 x 300 forward pass), what the
  guidance node spends every 0.3 s, and the classical baseline's for comparison;
- the wall time and steps that produced the shipped policy (from its metadata).

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/rl_throughput.py
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

import gymnasium as gym
import numpy as np
import torch
from drl_guidance.core.policy import SHIPPED_POLICY, load_policy
from drl_guidance.core.selection import build_guidance, select_guidance
from drl_guidance.env import MotionSyncEnv, PostGraspEnv
from drl_guidance.training.command import load_config
from drl_guidance.training.run import make_venv, new_model
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import episode_setup, sample_scenario
from machine import describe
from stable_baselines3.common.vec_env import DummyVecEnv


def env_steps_per_second(steps: int,
                         env_type: type[MotionSyncEnv] = MotionSyncEnv) -> tuple[float, float]:
    """Steps per second of one env, and the steps' time over that of their control ticks."""
    env = env_type(duration=420.0)
    env.reset(seed=1)
    action = np.zeros(7, dtype=np.float32)
    tick, in_ticks = EpisodeSim.tick, [0.0]

    def timed_tick(sim: EpisodeSim) -> None:
        begin = time.perf_counter()
        tick(sim)
        in_ticks[0] += time.perf_counter() - begin

    EpisodeSim.tick = timed_tick
    try:
        start = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        wall = time.perf_counter() - start
    finally:
        EpisodeSim.tick = tick
    return steps / wall, wall / in_ticks[0]


def vec_steps_per_second(n_envs: int, steps: int) -> float:
    venv = make_venv(replace(load_config(None), n_envs=n_envs, episode_duration=420.0))
    venv.set_attr('enabled', False)
    venv.reset()
    actions = np.zeros((n_envs, 7), dtype=np.float32)
    start = time.perf_counter()
    for _ in range(steps // n_envs):
        venv.step(actions)
    rate = (steps // n_envs) * n_envs / (time.perf_counter() - start)
    venv.close()
    return rate


class NullEnv(gym.Env):
    """MotionSync-v0's spaces and episode length, stepping at no cost: PPO's learner alone."""

    def __init__(self) -> None:
        reference = MotionSyncEnv(duration=420.0)
        self.observation_space = reference.observation_space
        self.action_space = reference.action_space
        self._length = round(reference.duration / reference.base_scenario.guidance_period)
        self._steps = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._steps = 0
        return np.zeros(self.observation_space.shape, dtype=np.float32), {}

    def step(self, action):
        self._steps += 1
        observation = np.zeros(self.observation_space.shape, dtype=np.float32)
        return observation, 0.0, False, self._steps >= self._length, {}


def ppo_steps_per_second(n_envs: int, steps: int, learner_alone: bool = False) -> float:
    """PPO environment steps per second, on MotionSync-v0 or (``learner_alone``) on NullEnv."""
    torch.set_num_threads(1)
    config = replace(load_config(None), n_envs=n_envs)
    if learner_alone:
        venv = DummyVecEnv([NullEnv] * n_envs)
    else:
        venv = make_venv(config)
        venv.set_attr('enabled', False)
    model = new_model(config, venv)
    model.learn(total_timesteps=config.ppo.n_steps * n_envs)       # warm-up: one update
    start = time.perf_counter()
    model.learn(total_timesteps=steps, reset_num_timesteps=False)
    rate = steps / (time.perf_counter() - start)
    venv.close()
    return rate


def guidance_latency_us(guidance_name: str, calls: int) -> float:
    sim = EpisodeSim(episode_setup(sample_scenario(np.random.default_rng(3))))
    guidance = build_guidance(select_guidance(sim.setup.guidance, guidance_name))
    nav = sim.nav_state()
    times = []
    for _ in range(calls):
        start = time.perf_counter()
        guidance(nav)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--n-envs', type=int, default=2)
    parser.add_argument('--steps', type=int, default=2000, help='env steps per measurement')
    parser.add_argument('--ppo-steps', type=int, default=8192)
    args = parser.parse_args()
    print(describe())
    rates, ratios = zip(*(env_steps_per_second(args.steps) for _ in range(args.repeats)),
                        strict=True)
    single = statistics.median(rates)
    print(f'MotionSync-v0, 1 env in process: {single:.0f} steps/s '
          f'({single * 0.3:.0f}x real time); a step costs {statistics.median(ratios):.2f}x '
          'its 30 control ticks')
    post_grasp = [env_steps_per_second(args.steps, PostGraspEnv) for _ in range(args.repeats)]
    print(f'PostGrasp-v0, 1 env in process: {statistics.median(r[0] for r in post_grasp):.0f} '
          f'steps/s; a step costs {statistics.median(r[1] for r in post_grasp):.2f}x its 30 '
          'control ticks')
    vec = statistics.median(vec_steps_per_second(args.n_envs, args.steps)
                            for _ in range(args.repeats))
    print(f'MotionSync-v0, {args.n_envs} envs in subprocesses: {vec:.0f} steps/s '
          f'({vec / single:.2f}x one env)')
    hidden = 'x'.join(map(str, load_config(None).ppo.hidden))
    ppo = statistics.median(ppo_steps_per_second(args.n_envs, args.ppo_steps)
                            for _ in range(args.repeats))
    learner = statistics.median(ppo_steps_per_second(args.n_envs, args.ppo_steps, True)
                                for _ in range(args.repeats))
    print(f'PPO training ({args.n_envs} envs, shipped config, {hidden} tanh actor and critic): '
          f'{ppo:.0f} env steps/s, beside {vec:.0f} for the envs alone and {learner:.0f} for '
          'the learner alone')
    for name in ('ppo', 'classical'):
        print(f'guidance latency per call, {name}: '
              f'{guidance_latency_us(name, 2000):.0f} us (median)')
    if SHIPPED_POLICY.is_file():
        meta = load_policy(SHIPPED_POLICY).meta
        print(f'shipped policy: {meta["ppo_timesteps"]} PPO steps, {meta["ppo_episodes"]} '
              f'episodes, {meta["wall_time_s"] / 60:.1f} min of training wall time '
              f'(warm start included)')


if __name__ == '__main__':
    main()
