"""``spacegnc policy export|import``: policies in the formats others load (entry point of
``spacegnc.commands``; the argparse side only: torch, onnx and SB3 load when it runs).

Exit 0 when written and checked, 2 on bad input (one line naming the file and the field).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

#: The tasks a policy can be imported for: the name, and where its servicer model comes from.
TASKS = ('motion_sync',)


def _source(name: str) -> Path:
    """``ppo`` (the shipped policy) or a path."""
    from .core.policy_check import SHIPPED_POLICY

    return SHIPPED_POLICY if name == 'ppo' else Path(name)


def policy_export(args: argparse.Namespace) -> int:
    """Write the policy file as ONNX and/or an SB3 zip, each checked against torch."""
    if args.onnx is None and args.sb3 is None:
        raise ValueError('export: give --onnx OUT, --sb3 OUT or both')
    if not (math.isfinite(args.atol) and args.atol > 0):
        raise ValueError(f'atol: must be a number > 0, got {args.atol}')
    from .core.policy import load_policy
    from .interop import export_onnx, export_sb3

    policy = load_policy(_source(args.file))
    if args.onnx is not None:
        worst = export_onnx(policy, args.onnx, args.atol)
        print(f'wrote {args.onnx}: onnxruntime matches torch to {worst:.2g} '
              f'(limit {args.atol:g})')
    if args.sb3 is not None:
        worst = export_sb3(policy, args.sb3, args.atol)
        print(f'wrote {args.sb3}: PPO.load(...).predict(deterministic=True) matches the policy '
              f'to {worst:.2g} (limit {args.atol:g})')
    return 0


def policy_import(args: argparse.Namespace) -> int:
    """Write the actor of an SB3 zip as a policy file for the task, checked against SB3."""
    from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup

    from .core.observation import MAX_JOINT_RATE
    from .interop import ATOL, import_sb3

    rate = MAX_JOINT_RATE if args.max_joint_rate is None else args.max_joint_rate
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f'max-joint-rate: must be a number > 0 rad/s, got {rate}')

    model = episode_setup(MotionSyncScenario()).guidance.model
    worst = import_sb3(args.zip, args.out, model, args.task, rate)
    print(f"wrote {args.out}: matches SB3's deterministic predict to {worst:.2g} "
          f'(limit {ATOL:g}); use it with --guidance {args.out} or -p policy_file:={args.out}')
    return 0


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``policy export`` and ``policy import`` to the ``spacegnc`` subcommands."""
    policy = commands.add_parser('policy', help='export a policy to ONNX / SB3, import from SB3')
    verbs = policy.add_subparsers(dest='policy_command', required=True)
    export = verbs.add_parser(
        'export', help='a policy file as ONNX (onnxruntime) and/or an SB3 PPO zip',
        description='Each output is checked before it is kept: onnxruntime and '
        'PPO.load(...).predict(deterministic=True) must give the actions of torch to --atol.')
    export.add_argument('file', help="policy file (.pt), or 'ppo' for the shipped policy")
    export.add_argument('--onnx', type=Path, metavar='OUT', help='write an ONNX policy here')
    export.add_argument('--sb3', type=Path, metavar='OUT', help='write an SB3 PPO zip here')
    export.add_argument('--atol', type=float, default=1e-6,
                        help="largest difference of an action from torch's that is accepted "
                        "(default 1e-6; onnxruntime's Tanh is an approximation)")
    export.set_defaults(handler=policy_export)
    imp = verbs.add_parser(
        'import', help="an SB3 model's actor (PPO, A2C, SAC, TD3, DDPG) as a policy file",
        description="The zip's observation and action spaces must fit the task. SB3 zips are "
        'cloudpickle: loading one runs the code it holds, so import only zips you trust; the '
        'policy file written is weights only.')
    imp.add_argument('zip', type=Path, metavar='SB3_ZIP', help='model saved by SB3 (.zip)')
    imp.add_argument('out', type=Path, metavar='OUT', help='policy file to write (.pt)')
    imp.add_argument('--task', choices=TASKS, default='motion_sync',
                     help='the task whose observation and action it must fit')
    imp.add_argument('--max-joint-rate', type=float,
                     help='rad/s an action of 1 asks for, as in training (default: '
                     "MotionSync-v0's, 0.06)")
    imp.set_defaults(handler=policy_import)
