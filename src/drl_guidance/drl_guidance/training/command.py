"""``spacegnc train motion_sync``: the argparse side only (torch is imported when it runs)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from spacegnc_util.core.dataclass_io import load_yaml

from .config import TrainConfig

CONFIG_NAME = 'train_motion_sync.yaml'


def default_config() -> Path:
    """The package's ``config/train_motion_sync.yaml`` (installed share, or the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory('drl_guidance')) / 'config' / CONFIG_NAME
    except (ImportError, LookupError):
        return Path(__file__).resolve().parents[2] / 'config' / CONFIG_NAME


def register(trainers: argparse._SubParsersAction) -> None:
    parser = trainers.add_parser(
        'motion_sync', help='PPO guidance for motion synchronisation (paper 000)',
        description='Imitation warm start on the classical baseline, then PPO (SB3) on '
        'MotionSync-v0; checkpoints, resume, progress.csv, training_curve.png, policy.pt.')
    parser.add_argument('--config', type=Path,
                        help=f'TrainConfig YAML (default: the package config, {CONFIG_NAME})')
    parser.add_argument('--steps', type=int, help='PPO environment steps (0.3 s each)')
    parser.add_argument('--seed', type=int, help='training seed')
    parser.add_argument('--n-envs', type=int, help='environments in parallel (default: config)')
    parser.add_argument('--out', type=Path, default=Path('results/train/motion_sync'),
                        help='run folder (checkpoints, logs, policy.pt)')
    parser.add_argument('--resume', action='store_true',
                        help='go on from the newest checkpoint in --out')
    parser.set_defaults(handler=_train)


def load_config(path: Path | None) -> TrainConfig:
    return load_yaml(TrainConfig, path or default_config(), 'config')


def _train(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    overrides = {'steps': args.steps, 'seed': args.seed, 'n_envs': args.n_envs}
    config = replace(config, **{k: v for k, v in overrides.items() if v is not None})
    from .run import train  # torch and SB3 load here, not for every spacegnc command
    policy = train(config, args.out, resume=args.resume)
    print(f'policy: {policy}')
    print(f'training curve: {args.out / "training_curve.png"}')
    return 0
