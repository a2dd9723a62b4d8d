"""How much PPO changed a warm-started actor (``python -m drl_guidance.training.policy_change
DIR``).

A run folder of ``spacegnc train`` holds the warm start's checkpoint (``warm_start.pt``) and the
final actor (``policy.pt``). The papers train from scratch; a run that starts from the baseline's
imitation must say what PPO itself did (issue 13): the relative change of the actor's weights,
and of its mean action on the states the final policy visits in the task's environment.
"""

from __future__ import annotations

import argparse
import copy
import json
from pathlib import Path

import numpy as np
import torch

from ..core.policy import load_policy
from .run import ENVS, actor_state


def policy_change(run_dir: Path, episodes: int = 2, seed: int = 101,
                  duration: float = 420.0) -> dict[str, float]:
    """The figures of the module docstring for the run in ``run_dir``."""
    final = load_policy(run_dir / 'policy.pt')
    warm_weights = actor_state(torch.load(run_dir / 'warm_start.pt', weights_only=True)['policy'])
    changed = sum(float(((value - warm_weights[name]) ** 2).sum())
                  for name, value in final.actor.state_dict().items())
    size = sum(float((value ** 2).sum()) for value in warm_weights.values())
    warm = copy.deepcopy(final)
    warm.actor.load_state_dict(warm_weights)
    env = ENVS[final.meta['trained_by'].split()[-1]](duration=duration)
    actions, differences = [], []
    for episode in range(episodes):
        observation, _ = env.reset(seed=seed + episode)
        done = False
        while not done:
            action = final.act(observation)
            actions.append(action)
            differences.append(action - warm.act(observation))
            observation, _, terminated, truncated, _ = env.step(action.astype(np.float32))
            done = terminated or truncated
    actions_rms = float(np.sqrt(np.mean(np.square(actions))))
    change = np.asarray(differences)
    return {'states': len(change), 'weights_relative_change': (changed / size) ** 0.5,
            'action_rms': actions_rms, 'action_change_rms': float(np.sqrt(np.mean(change ** 2))),
            'action_change_max': float(np.abs(change).max())}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description='How much PPO changed a warm-started actor.')
    parser.add_argument('run_dir', type=Path, help='a spacegnc train run folder')
    parser.add_argument('--episodes', type=int, default=2)
    parser.add_argument('--seed', type=int, default=101, help='of the first episode')
    args = parser.parse_args(argv)
    print(json.dumps(policy_change(args.run_dir, args.episodes, args.seed), indent=2))


if __name__ == '__main__':
    main()
