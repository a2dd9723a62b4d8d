"""MAPPO training of the three docking actors (``spacegnc train docking``), top to bottom.

Centralised training, decentralised execution, as TorchRL's MAPPO tutorial builds it: one actor
per chaser (``MultiAgentMLP(share_params=False)``, 2 x 256 tanh, TanhNormal actions), a
centralised critic on the global state (``centralized=True``: each agent's value head sees the
concatenated true states of all three, plus spin rate and time left), ``ClipPPOLoss`` (l2 value
loss, normalised advantages, rewards scaled by 0.01 for the loss only) and GAE, Table VI's
hyper-parameters (400 environments x 128 steps = 51 200 frames per update, gamma 0.99,
lambda 0.9, clip 0.14, entropy 0.001, critic coefficient 1) and the curriculum of Tables
VIII-IX scaled to the run's frame budget (or at ``--stage-ends`` with ``--learning-rates``).

The main deviation from the paper, so that a CPU's frames go to avoidance rather than to
finding the ports: ``--init lqr`` (the default) first fits the actors' means to the LQR
baseline by behaviour cloning on LQR rollouts of the training simulator (seconds), so MAPPO
starts from a controller that docks and spends its frames on what the LQR lacks (avoiding the
other chasers, fuel).
``--init random`` is the paper's start; ``--init DIR`` starts from the actors of an exported
policy folder (fine-tuning), with a fresh critic that trains alone for ``--critic-warmup``
updates before the actors move (a random critic's advantages would first undo them).

Options not in the paper, for fine-tuning under the evaluation's conditions: ``--heard-noise``
(white noise on what the agents hear of each other, :class:`.core.train_sim.TrainingSim`) and
``--action-penalty`` (Table V's P, 100, replaced in every stage; eq. (3)'s a^T P a on the force
in N is at most 0.005 per step at P = 100, too small to shape fuel use). For fuel (Table XII):
``--fuel-l1 W`` adds ``-W (|f_x| + |f_y|) period`` to every step's reward (per N s, the fuel
table's own integral, on the sampled command), and ``--mean-fuel-l1 B`` adds
``B mean(|mu_x| + |mu_y|)`` over the undocked agents of each minibatch to the loss, with ``mu``
the actor's deterministic command tanh(loc) in [-1, 1]: the deployed actor flies its mean, and
a penalty that only the sampled command pays can be met by narrowing the distribution (four
fine-tunes with a quadratic P left the deterministic fuel where it was). ``--fuel-clearance D``
leaves out of that loss the agents whose nearest heard neighbour is within D m, so the pressure
falls on the transit and not on the avoidance manoeuvres (unmasked, it cost collisions first).

Every update writes ``log.csv`` (frames, stage, training and evaluation statistics) and a
checkpoint (``checkpoint.pt``: networks, optimiser, counters); ``--resume`` continues from it.
The evaluation every ``eval_every`` updates runs the deterministic actors on 200 fixed
episodes: the mean episode reward in the training simulator (the paper's Fig. 1) and the
success rate in the evaluation simulator under Table X. At the end the three actors are
exported (weights only) with ``policy.yaml`` and ``curve.png``.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import torch
import yaml
from tensordict.nn import TensorDictModule
from tensordict.nn.distributions import NormalParamExtractor
from torch import nn
from torchrl.collectors import Collector
from torchrl.modules import MultiAgentMLP, ProbabilisticActor, TanhNormal
from torchrl.objectives import ClipPPOLoss, ValueEstimators
from tqdm import tqdm

from .core.comm import CommConfig
from .core.config import (
    CURRICULUM,
    N_AGENTS,
    RewardConfig,
    Stage,
    TaskConfig,
    stage_at,
    stage_for,
    task_for,
)
from .core.evaluation import evaluate
from .core.lqr import LqrController
from .core.observation import OBS_SIZE, STATE_SIZE
from .core.policy import (
    ACTION_SIZE,
    HIDDEN,
    PolicyController,
    load_actor,
    make_actor,
    save_actor,
)
from .core.train_sim import TrainingSim
from .env import DockingEnv
from .figures import plot_training_curve

LOG_COLUMNS = ('update', 'frames', 'wall_s', 'stage', 'lr', 'episodes', 'train_reward',
               'train_docked', 'train_collided', 'eval_reward', 'eval_success', 'eval_fuel')
#: Index of the docked flag in the critic's per-agent state (:meth:`TrainingSim.state`).
DOCKED_INDEX = 9
#: The nearest heard neighbour's relative position in the observation, m (scale 1).
NEIGHBOUR_SLICE = slice(6, 8)


@dataclass(frozen=True)
class TrainConfig:
    """One training run (Table VI unless noted)."""

    frames: int = 3_000_000
    seed: int = 0
    envs: int = 400
    steps_per_update: int = 128
    epochs: int = 4                  # not in the paper: PPO epochs per update
    minibatch: int = 6400            # not in the paper
    gamma: float = 0.99
    lmbda: float = 0.9
    clip: float = 0.14
    entropy: float = 0.001
    critic_coeff: float = 1.0
    max_grad_norm: float = 1.0       # not in the paper
    eval_every: int = 2
    eval_episodes: int = 200
    init: str = 'lqr'                # 'lqr', 'random' or an exported policy folder
    critic_warmup: int = 0           # updates training only the critic (for init from a folder)
    heard_noise: float = 0.0         # max sigma of the heard-position noise, m (not in the paper)
    action_penalty: float = 0.0      # P of eq. (3) in every stage; 0: Table V's
    fuel_l1: float = 0.0             # reward per N s of Table XII's fuel, every stage (ours)
    mean_fuel_l1: float = 0.0        # loss on the deterministic command's |mu_x| + |mu_y| (ours)
    fuel_clearance: float = 0.0      # ... only for agents whose nearest neighbour is beyond, m
    bc_steps: int = 1500
    reward_scale: float = 0.01       # not in the paper: the loss sees r * scale (eq. 3 as is)
    stage_ends: tuple[int, ...] = ()   # cumulative frames ending each stage; (): paper's shares
    learning_rates: tuple[float, ...] = ()   # one per stage; (): Table VIII's

    def __post_init__(self) -> None:
        for name in ('frames', 'envs', 'steps_per_update', 'epochs', 'minibatch', 'eval_every',
                     'eval_episodes'):
            if getattr(self, name) < 1:
                raise ValueError(f'{name}: must be >= 1, got {getattr(self, name)}')
        if self.stage_ends and (len(self.stage_ends) != len(CURRICULUM)
                                or list(self.stage_ends) != sorted(self.stage_ends)):
            raise ValueError(f'stage_ends: need {len(CURRICULUM)} increasing frame counts, '
                             f'got {list(self.stage_ends)}')
        if self.learning_rates and (len(self.learning_rates) != len(CURRICULUM)
                                    or min(self.learning_rates) <= 0):
            raise ValueError(f'learning_rates: need {len(CURRICULUM)} positive rates, '
                             f'got {list(self.learning_rates)}')
        if self.init not in ('lqr', 'random') and not Path(self.init).is_dir():
            raise ValueError(f"init: must be 'lqr', 'random' or a policy folder, got "
                             f'{self.init!r}')
        for name in ('critic_warmup', 'heard_noise', 'action_penalty', 'fuel_l1',
                     'mean_fuel_l1', 'fuel_clearance'):
            if not getattr(self, name) >= 0:
                raise ValueError(f'{name}: must be >= 0, got {getattr(self, name)}')

    @property
    def frames_per_update(self) -> int:
        return self.envs * self.steps_per_update

    @property
    def updates(self) -> int:
        return max(1, math.ceil(self.frames / self.frames_per_update))


# --- networks -------------------------------------------------------------------------------
def build_networks() -> tuple[ProbabilisticActor, TensorDictModule]:
    """The three actors (one MultiAgentMLP, parameters not shared) and the central critic."""
    actor_net = nn.Sequential(
        MultiAgentMLP(OBS_SIZE, 2 * ACTION_SIZE, N_AGENTS, centralized=False,
                      share_params=False, depth=2, num_cells=HIDDEN, activation_class=nn.Tanh),
        NormalParamExtractor())
    policy = ProbabilisticActor(
        TensorDictModule(actor_net, in_keys=[('agents', 'observation')],
                         out_keys=[('agents', 'loc'), ('agents', 'scale')]),
        in_keys=[('agents', 'loc'), ('agents', 'scale')], out_keys=[('agents', 'action')],
        distribution_class=TanhNormal, distribution_kwargs={'low': -1.0, 'high': 1.0},
        return_log_prob=True)
    # centralized: every value head sees the concatenated global state; not shared: each agent
    # has its own reward, and one shared head on the same input would give all three the same
    # value (a first run did, and its critic explained 0.4 % of the returns' variance).
    critic = TensorDictModule(
        MultiAgentMLP(STATE_SIZE, 1, N_AGENTS, centralized=True, share_params=False, depth=2,
                      num_cells=HIDDEN, activation_class=nn.Tanh),
        in_keys=[('agents', 'state')], out_keys=[('agents', 'state_value')])
    return policy, critic


def actor_mlp(policy: ProbabilisticActor) -> MultiAgentMLP:
    return policy.module[0].module[0]


def export_actors(policy: ProbabilisticActor) -> list[nn.Sequential]:
    """Agent ``i``'s slice of the MultiAgentMLP as a standalone actor (:mod:`.core.policy`)."""
    params = actor_mlp(policy).params
    actors = []
    for i in range(N_AGENTS):
        actor = make_actor()
        actor.load_state_dict({f'{layer}.{name}': params[layer][name][i].detach().clone()
                               for layer in params.keys() for name in ('weight', 'bias')})
        actors.append(actor.eval())
    return actors


def import_actors(policy: ProbabilisticActor, actors: list[nn.Module]) -> None:
    """The inverse of :func:`export_actors`: agent ``i``'s slice from ``actors[i]``."""
    params = actor_mlp(policy).params
    with torch.no_grad():
        for i, actor in enumerate(actors):
            state = actor.state_dict()
            for layer in params.keys():
                for name in ('weight', 'bias'):
                    params[layer][name][i].copy_(state[f'{layer}.{name}'])


# --- behaviour cloning of the LQR (the --init lqr warm start) -------------------------------
def clone_lqr(policy: ProbabilisticActor, task: TaskConfig, cfg: TrainConfig,
              scale: float = 0.5, limit: float = 0.7) -> float:
    """Fit each actor's mean to the LQR's action clipped to ``limit`` (its TanhNormal scale to
    ``scale``) on LQR rollouts; returns the final loss.

    The LQR saturates (bang-bang) most of the way; cloning that would put the pre-tanh means
    deep in tanh's flat tails, where PPO's exploration noise no longer changes the action (a
    first run cloned at 0.95 and never learned to avoid the other chasers). At ``limit`` 0.7
    the means sit where tanh still responds. The rollouts add N(0, 0.3) to the command so the
    data covers states around the LQR's trajectories; the label is the clean LQR action.
    """
    sim = TrainingSim(cfg.envs, task, stage_at(0.0).reward, cfg.seed + 1)
    lqr = LqrController(task)
    noise = torch.Generator().manual_seed(cfg.seed + 2)
    obs, labels = [], []
    for _ in range(task.steps):
        o = sim.observation()
        u = lqr(o)
        obs.append(o)
        labels.append(u)
        result = sim.step((u + 0.3 * torch.randn(u.shape, generator=noise)).clamp(-1, 1))
        sim.reset(result.terminated | result.truncated)
    x = torch.cat(obs)
    target = torch.atanh(torch.cat(labels).clamp(-limit, limit))
    net = policy.module[0].module
    optimiser = torch.optim.Adam(net.parameters(), lr=1e-3)
    gen = torch.Generator().manual_seed(cfg.seed + 3)
    loss = torch.tensor(0.0)
    for _ in range(cfg.bc_steps):
        idx = torch.randint(len(x), (1024,), generator=gen)
        loc, sd = net(x[idx])
        loss = ((loc - target[idx]) ** 2).mean() + ((sd - scale) ** 2).mean()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
    return float(loss.detach())


# --- evaluation -----------------------------------------------------------------------------
def evaluation_reward(controller: PolicyController, task: TaskConfig, episodes: int,
                      seed: int) -> float:
    """Mean over episodes of the summed (agent-mean) reward, training simulator, final stage."""
    sim = TrainingSim(episodes, task, stage_at(1.0).reward, seed)
    total = torch.zeros(episodes)
    alive = torch.ones(episodes, dtype=torch.bool)
    for _ in range(task.steps):
        result = sim.step(controller(sim.observation()))
        total += result.reward.mean(-1) * alive
        alive &= ~(result.terminated | result.truncated)
        if not alive.any():
            break
    return float(total.mean())


def evaluation_success(controller: PolicyController, task: TaskConfig, episodes: int
                       ) -> tuple[float, float]:
    """Share of ``episodes`` fixed episodes docked in the evaluation simulator, Table X, and the
    chasers' mean fuel (N s) in the docked ones (nan if none)."""
    rows = evaluate(controller, list(range(10**9, 10**9 + episodes)), task, CommConfig())
    fuel = [r[f'fuel_{i}'] for r in rows if r['success'] for i in range(N_AGENTS)]
    return (sum(r['success'] for r in rows) / len(rows),
            float(np.mean(fuel)) if fuel else float('nan'))


def mean_fuel(policy: ProbabilisticActor, batch, clearance: float = 0.0) -> torch.Tensor:
    """Mean over the undocked agents of ``batch`` whose nearest heard neighbour is farther than
    ``clearance`` (m) of the deterministic command's normalised ``|mu_x| + |mu_y|`` (the loss
    term of ``--mean-fuel-l1``; differentiable)."""
    obs = batch['agents', 'observation']
    loc, _ = policy.module[0].module(obs)
    neighbour = torch.linalg.vector_norm(obs[..., NEIGHBOUR_SLICE], dim=-1)
    active = (1.0 - batch['agents', 'state'][..., DOCKED_INDEX]) * (neighbour > clearance)
    fuel = torch.tanh(loc[..., :2]).abs().sum(-1)
    return (fuel * active).sum() / active.sum().clamp(min=1.0)


# --- the run --------------------------------------------------------------------------------
def train(cfg: TrainConfig, out: Path, resume: bool = False, progress: bool = True) -> Path:
    """Train, checkpointing every update into ``out``; returns the folder of the actors."""
    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    out.mkdir(parents=True, exist_ok=True)
    checkpoint = out / 'checkpoint.pt'
    task = TaskConfig()
    policy, critic = build_networks()
    loss_module = ClipPPOLoss(policy, critic, clip_epsilon=cfg.clip, entropy_coeff=cfg.entropy,
                              critic_coeff=cfg.critic_coeff, loss_critic_type='l2',
                              normalize_advantage=True)
    loss_module.set_keys(reward=('agents', 'reward'), action=('agents', 'action'),
                         value=('agents', 'state_value'), done=('agents', 'done'),
                         terminated=('agents', 'terminated'),
                         sample_log_prob=('agents', 'action_log_prob'))
    loss_module.make_value_estimator(ValueEstimators.GAE, gamma=cfg.gamma, lmbda=cfg.lmbda)
    optimiser = torch.optim.Adam(loss_module.parameters(), lr=stage_at(0.0).learning_rate)
    update, frames, wall, rows = 0, 0, 0.0, []
    if resume and checkpoint.is_file():
        state = torch.load(checkpoint, weights_only=True)
        loss_module.load_state_dict(state['loss'])
        optimiser.load_state_dict(state['optimiser'])
        update, frames, wall = int(state['update']), int(state['frames']), float(state['wall'])
        rows = _read_log(out / 'log.csv')[:update]
    elif cfg.init == 'lqr':
        start = time.perf_counter()
        loss = clone_lqr(policy, task, cfg)
        wall = time.perf_counter() - start
        print(f'behaviour cloning of the LQR: loss {loss:.4f} in {wall:.1f} s')
    elif cfg.init != 'random':
        import_actors(policy, [load_actor(Path(cfg.init) / f'actor_{i}.pt')
                               for i in range(N_AGENTS)])
    stage = stage_for(frames, cfg.frames, cfg.stage_ends)
    env = DockingEnv(cfg.envs, task_for(stage, task), stage_reward(stage, cfg),
                     cfg.seed + 1000 * update, reward_scale=cfg.reward_scale,
                     heard_sigma=cfg.heard_noise)
    collector = Collector(env, policy, frames_per_batch=cfg.frames_per_update, total_frames=-1,
                          auto_register_policy_transforms=False)
    running = torch.zeros(cfg.envs)
    bar = tqdm(total=cfg.updates, initial=update, desc='MAPPO docking', unit='update',
               disable=not progress)
    batches = iter(collector)
    while update < cfg.updates:
        start = time.perf_counter()
        stage = stage_for(frames, cfg.frames, cfg.stage_ends)
        env.sim.configure(task_for(stage, task), stage_reward(stage, cfg))
        lr = (cfg.learning_rates[stage.number - 1] if cfg.learning_rates
              else stage.learning_rate)
        for group in optimiser.param_groups:
            group['lr'] = lr
        data = next(batches)
        episodes = _episode_stats(data, running, cfg.reward_scale)
        _per_agent_flags(data)
        with torch.no_grad():
            loss_module.value_estimator(data, params=loss_module.critic_network_params,
                                        target_params=loss_module.target_critic_network_params)
        flat = data.reshape(-1)
        for _ in range(cfg.epochs):
            for idx in torch.randperm(len(flat)).split(cfg.minibatch):
                terms = loss_module(flat[idx])
                loss = terms['loss_critic']
                if update >= cfg.critic_warmup:
                    loss = loss + terms['loss_objective'] + terms['loss_entropy']
                    if cfg.mean_fuel_l1:
                        loss = loss + cfg.mean_fuel_l1 * mean_fuel(policy, flat[idx],
                                                                   cfg.fuel_clearance)
                optimiser.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(loss_module.parameters(), cfg.max_grad_norm)
                optimiser.step()
        collector.update_policy_weights_()
        update += 1
        frames += data.numel()
        row = {'update': update, 'frames': frames, 'stage': stage.number,
               'lr': lr, **episodes, 'eval_reward': '', 'eval_success': '', 'eval_fuel': ''}
        if update % cfg.eval_every == 0 or update == cfg.updates:
            controller = PolicyController(export_actors(policy))
            row['eval_reward'] = evaluation_reward(controller, task, cfg.eval_episodes,
                                                   cfg.seed + 77)
            row['eval_success'], row['eval_fuel'] = evaluation_success(
                controller, task, cfg.eval_episodes)
        wall += time.perf_counter() - start
        row['wall_s'] = round(wall, 1)
        rows.append(row)
        _write_log(out / 'log.csv', rows)
        _save_checkpoint(checkpoint, loss_module, optimiser, update, frames, wall)
        bar.set_postfix(stage=row['stage'], reward=f'{episodes["train_reward"]:.0f}',
                        docked=f'{episodes["train_docked"]:.2f}',
                        success=row['eval_success'] if row['eval_success'] == '' else
                        f'{row["eval_success"]:.2f}')
        bar.update()
    bar.close()
    collector.shutdown()
    return export(policy, cfg, out, rows, wall, frames)


def stage_reward(stage: Stage, cfg: TrainConfig) -> RewardConfig:
    """The stage's reward weights, with ``cfg.action_penalty`` as P when set and
    ``cfg.fuel_l1``'s fuel term."""
    reward = replace(stage.reward, fuel_l1=cfg.fuel_l1)
    return replace(reward, p_action=cfg.action_penalty) if cfg.action_penalty else reward


def _save_checkpoint(path: Path, loss_module: ClipPPOLoss, optimiser: torch.optim.Optimizer,
                     update: int, frames: int, wall: float) -> None:
    """Atomically (write, then rename): a kill mid-write leaves the previous checkpoint."""
    tmp = path.with_suffix('.tmp')
    torch.save({'loss': loss_module.state_dict(), 'optimiser': optimiser.state_dict(),
                'update': update, 'frames': frames, 'wall': wall}, tmp)
    tmp.replace(path)


def _episode_stats(data, running: torch.Tensor, reward_scale: float) -> dict:
    """Episodes that ended in this batch: mean summed reward (eq. 3, unscaled), docked and
    collided shares."""
    reward = data['next', 'agents', 'reward'].mean((-2, -1)) / reward_scale   # (envs, steps)
    done = data['next', 'done'][..., 0]
    docked = data['next', 'docked'][..., 0]
    collided = data['next', 'collided'][..., 0]
    returns, dock, hit = [], [], []
    for t in range(reward.shape[1]):
        running += reward[:, t]
        ended = done[:, t]
        returns += running[ended].tolist()
        dock += docked[ended, t].tolist()
        hit += collided[ended, t].tolist()
        running[ended] = 0.0
    n = len(returns)

    def mean(values: list) -> float:
        return float(np.mean(values)) if n else float('nan')

    return {'episodes': n, 'train_reward': mean(returns), 'train_docked': mean(dock),
            'train_collided': mean(hit)}


def _per_agent_flags(data) -> None:
    """Episode-level done/terminated expanded to the agents (the tutorial's layout for GAE)."""
    shape = data['next', 'agents', 'reward'].shape
    for key in ('done', 'terminated'):
        data.set(('next', 'agents', key), data['next', key].unsqueeze(-1).expand(shape))


def export(policy: ProbabilisticActor, cfg: TrainConfig, out: Path, rows: list[dict],
           wall: float, frames: int) -> Path:
    """Write ``actor_<i>.pt`` (weights only), ``policy.yaml``, ``curve.png`` into out/policy."""
    folder = out / 'policy'
    folder.mkdir(exist_ok=True)
    for i, actor in enumerate(export_actors(policy)):
        save_actor(folder / f'actor_{i}.pt', actor)
    plot_training_curve(rows, folder / 'curve.png')
    _write_log(folder / 'curve.csv', rows)
    meta = {'train_config': asdict(cfg), 'seed': cfg.seed, 'frames': frames,
            'wall_s': round(wall, 1), 'torch': str(torch.__version__),
            'actors': [f'actor_{i}.pt' for i in range(N_AGENTS)],
            'curve': 'curve.csv', 'final': {k: rows[-1][k] for k in LOG_COLUMNS} if rows else {}}
    (folder / 'policy.yaml').write_text(yaml.safe_dump(meta, sort_keys=False))
    return folder


def _write_log(path: Path, rows: list[dict]) -> None:
    with path.open('w', newline='') as stream:
        writer = csv.DictWriter(stream, LOG_COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def _read_log(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    with path.open() as stream:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(stream)]


def _number(text: str) -> int | float | str:
    """A log cell back as it was written: int, float, or '' (no evaluation that update)."""
    if text in ('', None):
        return ''
    try:
        return int(text)
    except ValueError:
        return float(text)


# --- the command ----------------------------------------------------------------------------
def _handler(args: argparse.Namespace) -> int:
    ends = tuple(int(x) for x in args.stage_ends.split(',')) if args.stage_ends else ()
    rates = tuple(float(x) for x in args.learning_rates.split(',')) if args.learning_rates else ()
    cfg = TrainConfig(frames=args.frames, seed=args.seed, envs=args.envs, init=args.init,
                      critic_warmup=args.critic_warmup, heard_noise=args.heard_noise,
                      action_penalty=args.action_penalty, fuel_l1=args.fuel_l1,
                      mean_fuel_l1=args.mean_fuel_l1, fuel_clearance=args.fuel_clearance,
                      stage_ends=ends,
                      learning_rates=rates)
    folder = train(cfg, Path(args.out), resume=args.resume)
    print(f'actors, policy.yaml and curve.png in {folder}')
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``docking`` to ``spacegnc train``."""
    parser = subparsers.add_parser('docking', help='MAPPO for paper 004 multi-agent docking')
    parser.add_argument('--frames', type=int, default=TrainConfig.frames,
                        help=f'environment frames (default {TrainConfig.frames})')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--envs', type=int, default=TrainConfig.envs,
                        help='parallel environments (default 400)')
    parser.add_argument('--init', default='lqr', metavar='lqr|random|DIR',
                        help='actor initialisation: behaviour cloning of the LQR, random, or '
                        'the actors of an exported policy folder')
    parser.add_argument('--critic-warmup', type=int, default=0, metavar='N',
                        help='first N updates train only the critic (use with --init DIR)')
    parser.add_argument('--heard-noise', type=float, default=0.0, metavar='SIGMA',
                        help='white noise on heard positions, sigma ~ U(0, SIGMA) m per episode '
                        '(velocities a quarter of it); default 0: the truth, as in the paper')
    parser.add_argument('--action-penalty', type=float, default=0.0, metavar='P',
                        help="eq. (3)'s P in every stage (default 0: Table V's 100)")
    parser.add_argument('--fuel-l1', type=float, default=0.0, metavar='W',
                        help="reward -W (|f_x| + |f_y|) period per step: Table XII's fuel in "
                        'N s (default 0, as in the paper)')
    parser.add_argument('--mean-fuel-l1', type=float, default=0.0, metavar='B',
                        help='loss B mean(|mu_x| + |mu_y|) on the deterministic normalised '
                        'command of the undocked agents (default 0)')
    parser.add_argument('--fuel-clearance', type=float, default=0.0, metavar='D',
                        help='--mean-fuel-l1 only for agents whose nearest heard neighbour is '
                        'farther than D m (default 0: all undocked agents)')
    parser.add_argument('--stage-ends', default='', metavar='F1,F2,F3,F4',
                        help='cumulative frames ending each curriculum stage (default: the '
                        "paper's shares of --frames)")
    parser.add_argument('--learning-rates', default='', metavar='A1,A2,A3,A4',
                        help="learning rate of each stage (default: Table VIII's)")
    parser.add_argument('--resume', action='store_true', help='continue from OUT/checkpoint.pt')
    parser.add_argument('--out', default='results/train/docking',
                        help='folder for the log, checkpoint and exported actors')
    parser.set_defaults(handler=_handler)
