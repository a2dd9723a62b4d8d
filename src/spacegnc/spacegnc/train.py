"""``spacegnc train SYSTEM``: training, each system's trainer a plug-in of its package.

The trainers are the entry points of the group ``spacegnc.trainers``, each a
``register(subparsers)`` adding ``spacegnc train <name>`` (``motion_sync``: drl_guidance's PPO,
``docking``: multi_agent_docking's MAPPO). Their modules import torch or Pinocchio, so they are
loaded when ``train`` is the subcommand being parsed, not for every ``spacegnc`` command.
"""

from __future__ import annotations

import argparse

from .cli import register_group

#: Entry-point group of the trainers: ``name = module:register``.
TRAINERS = 'spacegnc.trainers'


def _add_trainers(train: argparse.ArgumentParser) -> None:
    register_group(TRAINERS, train.add_subparsers(dest='system', required=True, metavar='SYSTEM'))


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``train`` to the ``spacegnc`` subcommands (the trainers once it is chosen)."""
    train = commands.add_parser('train', help='train a policy (progress, checkpoints, resume)')
    train.defer(_add_trainers)
