"""``spacegnc train motion_sync`` and ``spacegnc train joint_failure``: the argparse side only
(torch is imported when it runs)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from spacegnc_util.core.dataclass_io import load_yaml

from .config import TrainConfig

CONFIG_NAME = 'train_motion_sync.yaml'
FAILURE_CONFIG_NAME = 'train_joint_failure.yaml'


def default_config(name: str = CONFIG_NAME) -> Path:
    """The package's ``config/<name>`` (installed share, or the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory('drl_guidance')) / 'config' / name
    except (ImportError, LookupError):
        return Path(__file__).resolve().parents[2] / 'config' / name


def _common(parser: argparse.ArgumentParser, config_name: str, out: str) -> None:
    parser.add_argument('--config', type=Path,
                        help=f'TrainConfig YAML (default: the package config, {config_name})')
    parser.add_argument('--steps', type=int, help='PPO environment steps (0.3 s each)')
    parser.add_argument('--seed', type=int, help='training seed')
    parser.add_argument('--n-envs', type=int, help='environments in parallel (default: config)')
    parser.add_argument('--out', type=Path, default=Path(out),
                        help='run folder (checkpoints, logs, policy.pt)')
    parser.add_argument('--resume', action='store_true',
                        help='go on from the newest checkpoint in --out')
    parser.set_defaults(handler=_train, config_name=config_name)


def register(trainers: argparse._SubParsersAction) -> None:
    parser = trainers.add_parser(
        'motion_sync', help='PPO guidance for motion synchronisation (paper 000)',
        description='Imitation warm start on the classical baseline, then PPO (SB3) on '
        'MotionSync-v0; checkpoints, resume, progress.csv, training_curve.png, policy.pt.')
    _common(parser, CONFIG_NAME, 'results/train/motion_sync')


def register_joint_failure(trainers: argparse._SubParsersAction) -> None:
    parser = trainers.add_parser(
        'joint_failure', help='PPO fine-tuning under joint failures (paper 002)',
        description='PPO (SB3) on MotionSync-v0 with a locked joint in a share of the '
        'episodes, starting from --init (transfer learning, paper 002 cases b and c); with '
        'the failed-joint one-hot in the observation unless --no-observe.')
    _common(parser, FAILURE_CONFIG_NAME, 'results/train/joint_failure')
    parser.add_argument('--init', metavar='POLICY',
                        help="the policy file to start from ('ppo': the shipped one; "
                        "default: the config's init_policy)")
    parser.add_argument('--chance', type=float, help='chance of a failure per episode (0.5)')
    parser.add_argument('--joints', help='joints a failure falls on, e.g. 1,5,6,7 (all)')
    parser.add_argument('--latest', type=float,
                        help='draw the failure time in [0, LATEST] s (0: at the start)')
    parser.add_argument('--no-observe', dest='observe', action='store_false', default=None,
                        help="no failed-joint one-hot in the observation (the paper's agent)")


def load_config(path: Path | None, name: str = CONFIG_NAME) -> TrainConfig:
    return load_yaml(TrainConfig, path or default_config(name), 'config')


def _failure_overrides(args: argparse.Namespace, config: TrainConfig) -> TrainConfig:
    """``--init``, ``--chance``, ``--joints``, ``--latest``, ``--no-observe`` over the config."""
    from ..core.failure import FailureDraw
    joints = None
    if args.joints is not None:
        try:
            joints = tuple(int(j) for j in args.joints.split(','))
        except ValueError:
            raise ValueError(f'joints: expected joint numbers like 1,5,6,7, got '
                             f'{args.joints!r}') from None
    changes = {'chance': args.chance, 'joints': joints, 'latest': args.latest,
               'observe': args.observe}
    failure = FailureDraw(**{**config.failure.__dict__,
                             **{k: v for k, v in changes.items() if v is not None}})
    init = config.init_policy if args.init is None else args.init
    return replace(config, failure=failure, init_policy=init)


def _train(args: argparse.Namespace) -> int:
    config = load_config(args.config, args.config_name)
    overrides = {'steps': args.steps, 'seed': args.seed, 'n_envs': args.n_envs}
    config = replace(config, **{k: v for k, v in overrides.items() if v is not None})
    if args.config_name == FAILURE_CONFIG_NAME:
        config = _failure_overrides(args, config)
    from .run import train  # torch and SB3 load here, not for every spacegnc command
    policy = train(config, args.out, resume=args.resume)
    print(f'policy: {policy}')
    print(f'training curve: {args.out / "training_curve.png"}')
    return 0
