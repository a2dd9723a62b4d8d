"""The warm start: DAgger on the classical baseline, then a critic fitted to the returns.

Why: the papers train PPO from a random policy for 7500 episodes of 420 s (~10 M agent steps);
this machine steps ~600 agent steps/s on two cores, so that is hours. The damped-least-squares
baseline already solves the nominal task, so the actor starts as its imitation and PPO spends its
budget improving on it. DAgger (Ross, Gordon and Bagnell 2011) rather than plain behaviour
cloning: the states are those the learner itself visits, so its own errors are in the data.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import gymnasium as gym
import numpy as np
import torch
from numpy.typing import NDArray
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.vec_env import VecEnv

from ..core.selection import build_guidance
from .config import ImitationConfig

Array = NDArray[np.float32]


class ExpertLabels(gym.Wrapper):
    """Adds ``info['expert_action']``: the baseline's command, in action units, for the state
    just observed (the classical guidance of the episode's own setup), while ``enabled``.

    The label is the law's own rates, without the set-point anti-windup: the environment puts
    that around whatever acts (the policy learns what it can observe, :mod:`..core.setpoint_leak`).
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.enabled = True

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        self._expert = build_guidance(replace(self.env.unwrapped.sim.setup.guidance,
                                              setpoint_leak=0.0))
        if self.enabled:
            info['expert_action'] = self._label()
        return observation, info

    def step(self, action):
        observation, reward, terminated, truncated, info = self.env.step(action)
        if self.enabled:
            info['expert_action'] = self._label()
        return observation, reward, terminated, truncated, info

    def _label(self) -> Array:
        env = self.env.unwrapped
        rates = self._expert(env.sim.nav_state())
        return (np.asarray(rates) / env.max_joint_rate).astype(np.float32)


@dataclass
class Rollouts:
    """States visited, the expert's labels, and discounted returns where they are unbiased."""

    observations: Array
    labels: Array
    value_observations: Array
    returns: Array
    episode_returns: list[float]


def collect(venv: VecEnv, act: Callable[[Array, Array], Array], episodes: int,
            gamma: float) -> Rollouts:
    """Roll ``act(observations, expert_labels) -> actions`` out for ``episodes`` episodes."""
    observation = venv.reset()
    label = np.stack([info['expert_action'] for info in venv.reset_infos])
    open_runs: list[list[tuple[Array, Array, float]]] = [[] for _ in range(venv.num_envs)]
    done_runs: list[tuple[list[tuple[Array, Array, float]], bool]] = []
    while len(done_runs) < episodes:
        new_observation, rewards, dones, infos = venv.step(act(observation, label))
        next_label = np.empty_like(label)
        for i in range(venv.num_envs):
            open_runs[i].append((observation[i], label[i], float(rewards[i])))
            if dones[i]:
                done_runs.append((open_runs[i], bool(infos[i].get('TimeLimit.truncated'))))
                open_runs[i] = []
                next_label[i] = venv.reset_infos[i]['expert_action']
            else:
                next_label[i] = infos[i]['expert_action']
        observation, label = new_observation, next_label
    return _rollouts(done_runs, gamma)


def _rollouts(runs: list[tuple[list[tuple[Array, Array, float]], bool]],
              gamma: float) -> Rollouts:
    observations, labels, value_obs, returns, totals = [], [], [], [], []
    # A truncated episode's last steps miss the rewards beyond the limit: keep for the critic
    # only the steps whose return is complete to within gamma^horizon < 5e-3.
    horizon = int(np.ceil(np.log(5e-3) / np.log(gamma))) if gamma < 1.0 else None
    for steps, truncated in runs:
        obs = np.stack([s[0] for s in steps])
        rewards = np.array([s[2] for s in steps])
        g = np.empty_like(rewards)
        running = 0.0
        for k in range(len(rewards) - 1, -1, -1):
            running = rewards[k] + gamma * running
            g[k] = running
        keep = len(steps) - (horizon or len(steps)) if truncated else len(steps)
        observations.append(obs)
        labels.append(np.stack([s[1] for s in steps]))
        value_obs.append(obs[:max(keep, 0)])
        returns.append(g[:max(keep, 0)])
        totals.append(float(rewards.sum()))
    return Rollouts(np.concatenate(observations), np.concatenate(labels),
                    np.concatenate(value_obs), np.concatenate(returns).astype(np.float32),
                    totals)


def _fit(parameters: list[torch.nn.Parameter], predict: Callable[[torch.Tensor], torch.Tensor],
         inputs: Array, targets: Array, config: ImitationConfig,
         rng: np.random.Generator) -> float:
    """Mean-squared-error regression; returns the last epoch's mean loss."""
    optimiser = torch.optim.Adam(parameters, lr=config.learning_rate)
    x = torch.as_tensor(inputs)
    y = torch.as_tensor(targets).reshape(len(targets), -1)
    loss_sum = 0.0
    for _ in range(config.epochs):
        order = rng.permutation(len(x))
        loss_sum = 0.0
        for start in range(0, len(x), config.batch_size):
            batch = order[start:start + config.batch_size]
            loss = torch.nn.functional.mse_loss(predict(x[batch]), y[batch])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            loss_sum += loss.item() * len(batch)
    return loss_sum / len(x)


def actor_mean(policy: ActorCriticPolicy, observation: torch.Tensor) -> torch.Tensor:
    features = policy.extract_features(observation, policy.pi_features_extractor)
    return policy.action_net(policy.mlp_extractor.forward_actor(features))


def critic_value(policy: ActorCriticPolicy, observation: torch.Tensor) -> torch.Tensor:
    features = policy.extract_features(observation, policy.vf_features_extractor)
    return policy.value_net(policy.mlp_extractor.forward_critic(features))


def warm_start(policy: ActorCriticPolicy, venv: VecEnv, config: ImitationConfig, gamma: float,
               seed: int, report: Callable[[dict], None]) -> None:
    """DAgger rounds on ``venv`` (wrapped in :class:`ExpertLabels`), then the critic fit."""
    rng = np.random.default_rng(seed)
    actor_parameters = [*policy.mlp_extractor.policy_net.parameters(),
                        *policy.action_net.parameters()]
    critic_parameters = [*policy.mlp_extractor.value_net.parameters(),
                         *policy.value_net.parameters()]

    def learner(observation: Array, _label: Array) -> Array:
        with torch.no_grad():
            mean = actor_mean(policy, torch.as_tensor(observation)).numpy()
        return np.clip(mean, -1.0, 1.0)

    data_obs, data_labels = [], []
    rollouts = None
    for round_index in range(config.rounds):
        act = (lambda _obs, label: label) if round_index == 0 else learner
        rollouts = collect(venv, act, config.episodes_per_round, gamma)
        data_obs.append(rollouts.observations)
        data_labels.append(rollouts.labels)
        loss = _fit(actor_parameters, lambda x: actor_mean(policy, x),
                    np.concatenate(data_obs), np.concatenate(data_labels), config, rng)
        report({'round': round_index, 'roll_out': 'baseline' if round_index == 0 else 'policy',
                'samples': int(sum(len(o) for o in data_obs)), 'actor_mse': loss,
                'mean_return': float(np.mean(rollouts.episode_returns))})
    if rollouts is not None:
        final = collect(venv, learner, config.episodes_per_round, gamma)
        loss = (_fit(critic_parameters, lambda x: critic_value(policy, x),
                     final.value_observations, final.returns, config, rng)
                if len(final.returns) else '')   # episodes shorter than the return horizon
        report({'round': config.rounds, 'roll_out': 'policy', 'samples': len(final.returns),
                'critic_mse': loss, 'mean_return': float(np.mean(final.episode_returns))})
