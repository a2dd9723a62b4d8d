"""``spacegnc train motion_sync`` and ``spacegnc train post_grasp``: the argparse side only
(torch is imported when one runs)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from functools import partial
from pathlib import Path

from spacegnc_util.core.dataclass_io import load_yaml

from .config import PostGraspTrainConfig, TrainConfig

#: Per trainer: its config type, help line and environment (the config file is
#: ``config/train_<name>.yaml``).
TRAINERS = {
    'motion_sync': (TrainConfig, 'PPO guidance for motion synchronisation (paper 000)',
                    'MotionSync-v0'),
    'post_grasp': (PostGraspTrainConfig,
                   'PPO guidance for post-grasp reconfiguration (paper 001, case 1)',
                   'PostGrasp-v0'),
}


def default_config(name: str = 'motion_sync') -> Path:
    """The package's ``config/train_<name>.yaml`` (installed share, or the source tree)."""
    file_name = f'train_{name}.yaml'
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory('drl_guidance')) / 'config' / file_name
    except (ImportError, LookupError):
        return Path(__file__).resolve().parents[2] / 'config' / file_name


def register(trainers: argparse._SubParsersAction, name: str = 'motion_sync') -> None:
    config_type, summary, env_id = TRAINERS[name]
    parser = trainers.add_parser(
        name, help=summary,
        description=f'Imitation warm start on the classical baseline, then PPO (SB3) on '
        f'{env_id}; checkpoints, resume, progress.csv, training_curve.png, policy.pt.')
    parser.add_argument('--config', type=Path,
                        help=f'{config_type.__name__} YAML (default: the package config, '
                        f'train_{name}.yaml)')
    parser.add_argument('--steps', type=int, help='PPO environment steps (0.3 s each)')
    parser.add_argument('--seed', type=int, help='training seed')
    parser.add_argument('--n-envs', type=int, help='environments in parallel (default: config)')
    parser.add_argument('--out', type=Path, default=Path(f'results/train/{name}'),
                        help='run folder (checkpoints, logs, policy.pt)')
    parser.add_argument('--resume', action='store_true',
                        help='go on from the newest checkpoint in --out')
    parser.set_defaults(handler=partial(_train, name))


#: The ``post_grasp`` trainer's entry point.
register_post_grasp = partial(register, name='post_grasp')


def load_config(path: Path | None, name: str = 'motion_sync') -> TrainConfig:
    return load_yaml(TRAINERS[name][0], path or default_config(name), 'config')


def _train(name: str, args: argparse.Namespace) -> int:
    config = load_config(args.config, name)
    overrides = {'steps': args.steps, 'seed': args.seed, 'n_envs': args.n_envs}
    config = replace(config, **{k: v for k, v in overrides.items() if v is not None})
    from .run import train  # torch and SB3 load here, not for every spacegnc command
    policy = train(config, args.out, resume=args.resume)
    print(f'policy: {policy}')
    print(f'training curve: {args.out / "training_curve.png"}')
    return 0
