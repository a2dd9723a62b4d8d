"""Throughput of multi-agent docking: training frames per second, 10 000 evaluation episodes.

Prints:
- training-simulator frames per second (400 environments, zero actions: the environment alone);
- MAPPO training frames per second (collection + GAE + 4 PPO epochs, one update of 51 200
  frames, one thread);
- the wall time of ``--episodes`` evaluation episodes (Table X links) of the shipped actors and
  of the LQR, through the campaign runner as ``spacegnc mc docking`` runs them (2 workers)
  and in one process (goal: 10 000 in under 5 minutes);
- the wall time and frames that produced the shipped actors (their policy.yaml).

    source ros2_ws/install/setup.bash && .venv/bin/python benchmarks/docking_throughput.py
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import torch
import yaml
from machine import describe
from monte_carlo.campaign import Options, load_campaign, run_campaign
from multi_agent_docking.campaign import controller, shipped_policy
from multi_agent_docking.core.comm import CommConfig
from multi_agent_docking.core.config import RewardConfig, TaskConfig
from multi_agent_docking.core.evaluation import evaluate
from multi_agent_docking.core.train_sim import TrainingSim
from multi_agent_docking.training import TrainConfig, train


def sim_frames_per_second(steps: int = 120) -> float:
    sim = TrainingSim(400, TaskConfig(), RewardConfig(), 0)
    action = torch.zeros(400, 3, 3)
    start = time.perf_counter()
    for _ in range(steps):
        sim.observation()
        result = sim.step(action)
        sim.reset(result.terminated | result.truncated)
    return 400 * steps / (time.perf_counter() - start)


def training_frames_per_second() -> float:
    """One MAPPO update (collection, GAE, PPO epochs) of 51 200 frames: the second of three,
    after the LQR cloning and before the final evaluation."""
    with tempfile.TemporaryDirectory() as folder:
        train(TrainConfig(frames=3 * 51_200, eval_every=10**6), Path(folder), progress=False)
        rows = (Path(folder) / 'log.csv').read_text().splitlines()
        walls = [float(line.split(',')[2]) for line in rows[1:]]
        return 51_200 / (walls[1] - walls[0])


def campaign_wall(guidance: str, episodes: int) -> float:
    campaign = load_campaign('docking', guidance=guidance)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        run_campaign(campaign, Path(folder), Options(runs=episodes, workers=2, progress=False,
                                                     report=False))
        return time.perf_counter() - start


def inprocess_wall(guidance: str, episodes: int) -> float:
    task = TaskConfig()
    policy = controller(guidance, task)
    start = time.perf_counter()
    evaluate(policy, list(range(episodes)), task, CommConfig())
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--episodes', type=int, default=10_000)
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(describe() + f', torch {torch.__version__}')
    print(f'training simulator: {sim_frames_per_second():,.0f} frames/s (400 envs, 1 thread)')
    print(f'MAPPO training: {training_frames_per_second():,.0f} frames/s (one 51 200-frame '
          'update, 1 thread)')
    for guidance in ('mappo', 'lqr'):
        print(f'{args.episodes} evaluation episodes, {guidance}: '
              f'{campaign_wall(guidance, args.episodes):.1f} s via the campaign runner '
              f'(2 workers), {inprocess_wall(guidance, args.episodes):.1f} s in one process')
    meta = yaml.safe_load((shipped_policy() / 'policy.yaml').read_text())
    print(f'shipped actors: {meta["frames"]:,} frames in {meta["wall_s"]:.0f} s of training')


if __name__ == '__main__':
    main()
