"""``spacegnc train motion_sync``, ``post_grasp`` and ``joint_failure``: the argparse side only
(torch is imported when one runs)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from functools import partial
from pathlib import Path

from spacegnc_util.core.dataclass_io import load_yaml

from .config import PostGraspTrainConfig, TrainConfig

#: Per trainer: its config type, help line and description (the config file is
#: ``config/train_<name>.yaml``).
TRAINERS = {
    'motion_sync': (TrainConfig, 'PPO guidance for motion synchronisation (paper 000)',
                    'Imitation warm start on the classical baseline, then PPO (SB3) on '
                    'MotionSync-v0'),
    'post_grasp': (PostGraspTrainConfig,
                   'PPO guidance for post-grasp reconfiguration (paper 001, case 1)',
                   'Imitation warm start on the classical baseline, then PPO (SB3) on '
                   'PostGrasp-v0'),
    'joint_failure': (TrainConfig, 'PPO fine-tuning under joint failures (paper 002)',
                      'PPO (SB3) on MotionSync-v0 with a locked joint in a share of the '
                      'episodes, starting from --init (transfer learning, paper 002 cases b '
                      'and c); with the failed-joint one-hot in the observation unless '
                      '--no-observe'),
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
    config_type, summary, description = TRAINERS[name]
    parser = trainers.add_parser(
        name, help=summary,
        description=f'{description}; checkpoints, resume, progress.csv, training_curve.png, '
        'policy.pt.')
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
    if name == 'joint_failure':
        _failure_arguments(parser)
    parser.set_defaults(handler=partial(_train, name))


#: The ``post_grasp`` and ``joint_failure`` trainers' entry points.
register_post_grasp = partial(register, name='post_grasp')
register_joint_failure = partial(register, name='joint_failure')


def _failure_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--init', metavar='POLICY',
                        help="the policy file to start from ('ppo': the shipped one; "
                        "default: the config's init_policy)")
    parser.add_argument('--chance', type=float, help='chance of a failure per episode (0.5)')
    parser.add_argument('--joints', help='joints a failure falls on, e.g. 1,5,6,7 (all)')
    parser.add_argument('--latest', type=float,
                        help='draw the failure time in [0, LATEST] s (0: at the start)')
    parser.add_argument('--no-observe', dest='observe', action='store_false', default=None,
                        help="no failed-joint one-hot in the observation (the paper's agent)")


def load_config(path: Path | None, name: str = 'motion_sync') -> TrainConfig:
    return load_yaml(TRAINERS[name][0], path or default_config(name), 'config')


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


def _train(name: str, args: argparse.Namespace) -> int:
    config = load_config(args.config, name)
    overrides = {'steps': args.steps, 'seed': args.seed, 'n_envs': args.n_envs}
    config = replace(config, **{k: v for k, v in overrides.items() if v is not None})
    if name == 'joint_failure':
        config = _failure_overrides(args, config)
    from .run import train  # torch and SB3 load here, not for every spacegnc command
    policy = train(config, args.out, resume=args.resume)
    print(f'policy: {policy}')
    print(f'training curve: {args.out / "training_curve.png"}')
    return 0
