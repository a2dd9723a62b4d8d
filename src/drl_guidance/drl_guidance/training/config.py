"""What a training run is made of, as one frozen config (YAML: ``config/train_motion_sync.yaml``).

Defaults are the papers' settings where they give one (paper 000: actor and critic 3 x 300 tanh,
Gaussian policy, lr 1e-5; paper 002 Table 2: clip 0.2, entropy 0.01, discount 0.95, GAE 0.99,
agent step 0.3 s) and the choices measured here where they are silent (see the README).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from episode_loop.tasks.motion_sync import Randomisation
from episode_loop.tasks.post_grasp import Randomisation as PostGraspRandomisation
from spacegnc_util.core.validation import (
    require,
    require_choice,
    require_non_negative,
    require_positive,
)

from ..core.failure import FailureDraw

LR_SCHEDULES = ('constant', 'linear')


@dataclass(frozen=True)
class PpoConfig:
    """Stable-Baselines3 PPO settings.

    :param learning_rate: Adam step size (paper 000: 1e-5).
    :param lr_schedule: ``constant`` or ``linear`` (decays to 0 at the last step).
    :param n_steps: rollout length per environment between updates.
    :param batch_size: minibatch size.  :param n_epochs: passes over each rollout.
    :param gamma: discount (paper 002: 0.95).  :param gae_lambda: GAE factor (paper 002: 0.99).
    :param clip_range: PPO ratio clip (0.2).  :param ent_coef: entropy weight (0.01).
    :param vf_coef: value-loss weight.  :param max_grad_norm: gradient clip.
    :param hidden: widths of the actor's and the critic's hidden layers (3 x 300).
    :param log_std_init: initial log standard deviation of the Gaussian, action units.
    """

    learning_rate: float = 1e-5
    lr_schedule: str = 'constant'
    n_steps: int = 1024
    batch_size: int = 256
    n_epochs: int = 10
    gamma: float = 0.95
    gae_lambda: float = 0.99
    clip_range: float = 0.2
    ent_coef: float = 0.01
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    hidden: tuple[int, ...] = (300, 300, 300)
    log_std_init: float = -2.3

    def __post_init__(self) -> None:
        require_positive('ppo.learning_rate', self.learning_rate)
        require_choice('ppo.lr_schedule', self.lr_schedule, LR_SCHEDULES)
        for name in ('n_steps', 'batch_size', 'n_epochs'):
            require(getattr(self, name) >= 1, f'ppo.{name}', 'must be >= 1')
        for name in ('gamma', 'gae_lambda', 'clip_range'):
            value = getattr(self, name)
            require(0.0 < value <= 1.0, f'ppo.{name}', f'must be in (0, 1], got {value!r}')
        for name in ('ent_coef', 'vf_coef', 'max_grad_norm'):
            require_non_negative(f'ppo.{name}', getattr(self, name))
        require(len(self.hidden) >= 1 and all(h >= 1 for h in self.hidden), 'ppo.hidden',
                'needs at least one layer, each >= 1 wide')


@dataclass(frozen=True)
class ImitationConfig:
    """The warm start: DAgger (Ross et al. 2011) on the classical baseline's joint rates.

    Round 0 rolls out the baseline itself, each later round the current policy's mean action;
    every state visited is labelled with the baseline's command and the actor is regressed on
    all of them. The critic is then fitted to the discounted returns of the last round.

    :param rounds: rollout rounds (0: no warm start, PPO from a random policy).
    :param episodes_per_round: episodes collected each round.
    :param epochs: passes over the aggregated data after each round.
    :param batch_size: minibatch size.  :param learning_rate: Adam step size.
    """

    rounds: int = 4
    episodes_per_round: int = 8
    epochs: int = 30
    batch_size: int = 256
    learning_rate: float = 1e-3

    def __post_init__(self) -> None:
        require_non_negative('imitation.rounds', self.rounds)
        for name in ('episodes_per_round', 'epochs', 'batch_size'):
            require(getattr(self, name) >= 1, f'imitation.{name}', 'must be >= 1')
        require_positive('imitation.learning_rate', self.learning_rate)


@dataclass(frozen=True)
class TrainConfig:
    """One training run.

    :param steps: PPO environment steps (0.3 s each) after the warm start.
    :param seed: seeds the networks, the environments' draws and the warm start.
    :param n_envs: environments stepped in parallel, one process each.
    :param episode_duration: length of training episodes, s (paper 000: 420).
    :param checkpoint_every: environment steps between checkpoints.
    :param ppo: PPO settings.  :param imitation: the warm start.
    :param randomisation: per-episode ranges (paper 000's by default).
    :param failure: joint failures drawn per episode (paper 002; chance 0 and no one-hot:
        paper 000's training).
    :param init_policy: start the actor from this policy file instead of the warm start
        (paper 002's transfer learning; a 33-input actor widened to the one-hot gets zero
        weights on it, so it starts as the policy it came from); '' = no.
    """

    #: The task trained on (``spacegnc train <task>``; its environment in ``run.ENVS``).
    task: ClassVar[str] = 'motion_sync'

    steps: int = 60_000
    seed: int = 0
    n_envs: int = 2
    episode_duration: float = 420.0
    checkpoint_every: int = 20_000
    ppo: PpoConfig = field(default_factory=PpoConfig)
    imitation: ImitationConfig = field(default_factory=ImitationConfig)
    randomisation: Randomisation = field(default_factory=Randomisation)
    failure: FailureDraw = field(default_factory=lambda: FailureDraw(chance=0.0, observe=False))
    init_policy: str = ''

    def __post_init__(self) -> None:
        require_non_negative('steps', self.steps)
        require(self.n_envs >= 1, 'n_envs', 'must be >= 1')
        require_positive('episode_duration', self.episode_duration)
        require(self.checkpoint_every >= 1, 'checkpoint_every', 'must be >= 1')
        require(self.failure.latest < self.episode_duration, 'failure.latest',
                f'must be before the end of an episode ({self.episode_duration:g} s)')

    @property
    def draws_failures(self) -> bool:
        return self.failure.chance > 0.0 or self.failure.observe


@dataclass(frozen=True)
class PostGraspTrainConfig(TrainConfig):
    """A training run on paper 001's post-grasp task (YAML: ``config/train_post_grasp.yaml``).

    :param randomisation: per-episode ranges (paper 001 trains on case 1 only: 20 kg, rigid).
    """

    task: ClassVar[str] = 'post_grasp'
    randomisation: PostGraspRandomisation = field(default_factory=PostGraspRandomisation)
