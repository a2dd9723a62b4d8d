"""TorchRL environment over the training simulator (:mod:`.core.train_sim`).

One group ``agents`` of three chasers: ``("agents", "observation")`` (B, 3, 10) for the actors,
``("agents", "state")`` (B, 3, 12) for the centralised critic (which concatenates the three),
``("agents", "action")`` (B, 3, 3) in [-1, 1], ``("agents", "reward")`` (B, 3, 1); ``done``,
``terminated`` and ``truncated`` (B, 1) for the whole episode, which is how TorchRL's MAPPO
tutorial lays out a VMAS environment. Partial resets follow ``_reset``.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from .core.config import N_AGENTS, RewardConfig, TaskConfig
from .core.observation import OBS_SIZE, STATE_SIZE
from .core.policy import ACTION_SIZE
from .core.train_sim import TrainingSim


class DockingEnv(EnvBase):
    """``batch`` docking environments stepped together."""

    def __init__(self, batch: int, task: TaskConfig, reward: RewardConfig, seed: int,
                 reward_scale: float = 1.0, heard_sigma: float = 0.0) -> None:
        """:param reward_scale: the rewards are returned times this (learning only).
        :param heard_sigma: see :class:`.core.train_sim.TrainingSim`."""
        super().__init__(batch_size=torch.Size([batch]), device='cpu')
        self.sim = TrainingSim(batch, task, reward, seed, heard_sigma)
        self.reward_scale = reward_scale
        b, n = batch, N_AGENTS
        flag = Categorical(2, shape=(b, 1), dtype=torch.bool)
        # docked (all three) and collided: episode outcome flags for the training log.
        self.observation_spec = Composite(agents=Composite(
            observation=Unbounded(shape=(b, n, OBS_SIZE)),
            state=Unbounded(shape=(b, n, STATE_SIZE)), shape=(b, n)),
            docked=flag.clone(), collided=flag.clone(), shape=(b,))
        self.action_spec = Composite(agents=Composite(
            action=Bounded(-1.0, 1.0, shape=(b, n, ACTION_SIZE)), shape=(b, n)), shape=(b,))
        self.reward_spec = Composite(agents=Composite(
            reward=Unbounded(shape=(b, n, 1)), shape=(b, n)), shape=(b,))
        self.done_spec = Composite(done=flag, terminated=flag.clone(), truncated=flag.clone(),
                                   shape=(b,))

    def _observe(self, out: TensorDict, **agents: torch.Tensor) -> TensorDict:
        """``out`` with the ``agents`` group (its batch size is (envs, agents))."""
        out.set('agents', TensorDict({'observation': self.sim.observation(),
                                      'state': self.sim.state(), **agents},
                                     batch_size=(self.sim.batch, N_AGENTS)))
        return out

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = torch.ones(self.sim.batch, dtype=torch.bool)
        if tensordict is not None and '_reset' in tensordict.keys():
            mask = tensordict['_reset'].reshape(-1)
        self.sim.reset(mask)
        false = torch.zeros(self.sim.batch, 1, dtype=torch.bool)
        out = TensorDict({name: false.clone() for name in ('done', 'terminated', 'truncated',
                                                           'docked', 'collided')},
                         batch_size=self.batch_size)
        return self._observe(out)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        result = self.sim.step(tensordict['agents', 'action'])
        out = TensorDict({'done': (result.terminated | result.truncated)[:, None],
                          'terminated': result.terminated[:, None],
                          'truncated': result.truncated[:, None]}, batch_size=self.batch_size)
        out.set('docked', result.docked.all(-1, keepdim=True))
        out.set('collided', result.collided[:, None])
        return self._observe(out, reward=self.reward_scale * result.reward[..., None])

    def _set_seed(self, seed: int | None) -> None:
        """Seeding is fixed at construction (the simulator's generators)."""
