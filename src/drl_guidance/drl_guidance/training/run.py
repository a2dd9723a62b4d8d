"""A training run in a folder: warm start, PPO with checkpoints, resume, log, curve, policy file.

The folder holds everything a run needs to go on after a kill and everything it produced::

    config.yaml            the TrainConfig (a resume must match it, ``steps`` aside)
    imitation.csv          the warm start's rounds
    warm_start.pt          the model's state after the warm start (a resume skips the warm start)
    checkpoints/ppo_N.pt   every ``checkpoint_every`` steps (the two newest are kept), and
    checkpoints/ppo_N.json its steps, episodes and accumulated wall time
    progress.csv           one row per finished PPO episode, appended as they end
    training_curve.png     episode return against episodes
    policy.pt, policy.yaml the actor (weights only) and its provenance, at the end

A resume runs no code from the folder: the model is built anew from ``config.yaml`` (plain
YAML) and given the state of ``warm_start.pt`` or ``ppo_N.pt``, tensors and numbers only (the
policy's and its Adam optimiser's ``state_dict``, the step and update counters), read with
``torch.load(weights_only=True)``. SB3's own ``.zip`` (``model.save``/``PPO.load``) is not used:
its ``data`` is cloudpickle, and a crafted one runs its code when loaded.
"""

from __future__ import annotations

import csv
import json
import os
import platform
import re
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import stable_baselines3
import torch
import yaml
from spacegnc_util.core.dataclass_io import load_yaml, to_dict
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv
from tqdm import tqdm

from ..core.observation import MAX_JOINT_RATE, observation_layout, observation_size
from ..core.policy import load_policy, save_policy
from ..env import MotionSyncEnv, PostGraspEnv
from .config import TrainConfig
from .curve import plot_training_curve
from .imitation import ExpertLabels, warm_start

PROGRESS_FIELDS = ('episode', 'timesteps', 'return', 'length', 'final_inside', 'wall_s')
IMITATION_FIELDS = ('round', 'roll_out', 'samples', 'actor_mse', 'critic_mse', 'mean_return')
STATE_FORMAT = 'spacegnc-ppo-state/1'
_CHECKPOINT_META = re.compile(r'ppo_(\d+)\.json')


def save_state(model: PPO, path: Path) -> Path:
    """The model's state as plain tensors and numbers (atomically: write, then rename)."""
    state = {'format': STATE_FORMAT, 'policy': model.policy.state_dict(),
             'optimizer': model.policy.optimizer.state_dict(),
             'num_timesteps': int(model.num_timesteps), 'n_updates': int(model._n_updates)}
    tmp = path.with_suffix('.tmp')
    torch.save(state, tmp)
    tmp.replace(path)
    return path


def load_state(model: PPO, path: Path) -> None:
    """Give ``model`` (built from the run's config) the state of ``path`` (see
    :func:`save_state`); a ValueError names the file when it is not such a state or does not
    fit the model. Nothing in the file is code: it is read with ``weights_only=True``."""
    where = f'resume: {path}'
    try:
        state = torch.load(path, map_location='cpu', weights_only=True)
    except Exception as exc:    # pickle, zip or unsafe-global errors of a bad or crafted file
        raise ValueError(f'{where}: not a weights-only model state ({type(exc).__name__}: '
                         f'{str(exc).splitlines()[0] if str(exc) else ""})') from None
    if not isinstance(state, dict) or state.get('format') != STATE_FORMAT:
        raise ValueError(f'{where}: format is not {STATE_FORMAT!r}')
    for key in ('num_timesteps', 'n_updates'):
        value = state.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f'{where}: {key} must be an integer >= 0, got {value!r}')
    try:
        model.policy.load_state_dict(state.get('policy'))
        model.policy.optimizer.load_state_dict(state.get('optimizer'))
    except (AttributeError, KeyError, RuntimeError, TypeError, ValueError) as exc:
        raise ValueError(f"{where}: does not fit the networks of this run's config "
                         f'({type(exc).__name__}: {str(exc).splitlines()[0]})') from None
    model.num_timesteps = state['num_timesteps']
    model._n_updates = state['n_updates']


def _append_row(path: Path, fields: tuple[str, ...], row: dict[str, Any]) -> None:
    """One CSV row (absent fields empty), the header first when the file is new."""
    new = not path.is_file()
    with path.open('a', newline='') as stream:
        writer = csv.DictWriter(stream, fields, restval='')
        if new:
            writer.writeheader()
        writer.writerow(row)


def actor_state(policy_state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The actor's tensors of an SB3 policy's ``state_dict``, named as a policy file names
    them (``mlp_extractor.policy_net.*`` -> ``policy_net.*``, ``action_net.*``)."""
    return {key.removeprefix('mlp_extractor.'): value for key, value in policy_state.items()
            if key.startswith(('mlp_extractor.policy_net.', 'action_net.'))}


#: The environment of each task trained on.
ENVS = {'motion_sync': MotionSyncEnv, 'post_grasp': PostGraspEnv}


def make_venv(config: TrainConfig) -> VecEnv:
    """``n_envs`` environments of the config's task, one process each (one in-process when 1)."""
    return make_vec_env(
        ENVS[config.task], n_envs=config.n_envs, seed=config.seed, wrapper_class=ExpertLabels,
        env_kwargs={'randomisation': config.randomisation,
                    'duration': config.episode_duration,
                    'failure': config.failure if config.draws_failures else None},
        monitor_kwargs={'info_keywords': ('inside',)},
        vec_env_cls=SubprocVecEnv if config.n_envs > 1 else DummyVecEnv)


def new_model(config: TrainConfig, venv: VecEnv) -> PPO:
    ppo = config.ppo
    lr = ppo.learning_rate
    schedule = (lambda remaining: lr * remaining) if ppo.lr_schedule == 'linear' else lr
    return PPO(
        'MlpPolicy', venv, learning_rate=schedule, n_steps=ppo.n_steps,
        batch_size=ppo.batch_size, n_epochs=ppo.n_epochs, gamma=ppo.gamma,
        gae_lambda=ppo.gae_lambda, clip_range=ppo.clip_range, ent_coef=ppo.ent_coef,
        vf_coef=ppo.vf_coef, max_grad_norm=ppo.max_grad_norm, seed=config.seed, verbose=0,
        policy_kwargs={'net_arch': {'pi': list(ppo.hidden), 'vf': list(ppo.hidden)},
                       'activation_fn': torch.nn.Tanh, 'log_std_init': ppo.log_std_init})


def _resolve_policy(path: str | Path) -> Path:
    """``ppo``: the shipped policy; else the path."""
    from ..core.policy import SHIPPED_POLICY
    return SHIPPED_POLICY if str(path) == 'ppo' else Path(path)


def init_from_policy(model: PPO, path: str | Path) -> None:
    """Give ``model``'s actor the weights of a policy file (paper 002's transfer learning).

    The first layer's input columns the file lacks (the failed-joint one-hot of a 33-input
    policy widened to 40) get zero weights, so the actor starts as the policy it came from;
    the critic and the log-std are the new model's.
    """
    policy = load_policy(_resolve_policy(path))
    state = model.policy.state_dict()
    for name, tensor in policy.actor.state_dict().items():
        key = 'mlp_extractor.' + name if name.startswith('policy_net.') else name
        target = state[key]
        if target.shape == tensor.shape:
            state[key] = tensor.clone()
        elif name == 'policy_net.0.weight' and target.shape[0] == tensor.shape[0] \
                and target.shape[1] > tensor.shape[1]:
            widened = torch.zeros_like(target)
            widened[:, :tensor.shape[1]] = tensor
            state[key] = widened
        else:
            raise ValueError(f'init_policy {path}: {name} is {list(tensor.shape)}, this run '
                             f'builds {list(target.shape)}')
    model.policy.load_state_dict(state)


class TrainingLog(BaseCallback):
    """Progress bar with ETA, one CSV row per finished episode, checkpoints, the curve."""

    def __init__(self, run: TrainingRun, total: int, wall_before: float) -> None:
        super().__init__()
        self.run = run
        self.total = total
        self.wall_before = wall_before
        self.next_checkpoint = 0
        self.bar: tqdm | None = None

    def _on_training_start(self) -> None:
        self.start = time.perf_counter()
        every = self.run.config.checkpoint_every
        self.next_checkpoint = (self.num_timesteps // every + 1) * every
        self.episodes = self.run.episodes_logged()
        self.recent: list[float] = []
        self.bar = tqdm(total=self.total, initial=self.num_timesteps, unit='step',
                        desc='PPO', dynamic_ncols=True, mininterval=2.0)

    def wall(self) -> float:
        return self.wall_before + time.perf_counter() - self.start

    def _on_step(self) -> bool:
        for info in self.locals['infos']:
            episode = info.get('episode')
            if episode is None:
                continue
            self.episodes += 1
            self.recent = [*self.recent[-19:], float(episode['r'])]
            self.run.log_episode({
                'episode': self.episodes, 'timesteps': self.num_timesteps,
                'return': round(float(episode['r']), 6), 'length': int(episode['l']),
                'final_inside': int(bool(info.get('inside'))), 'wall_s': round(self.wall(), 1)})
        self.bar.update(self.num_timesteps - self.bar.n)
        if self.recent:
            self.bar.set_postfix(episodes=self.episodes,
                                 mean_return=f'{np.mean(self.recent):.2f}', refresh=False)
        return True

    def _on_rollout_start(self) -> None:
        """Checkpoint between an update and the next roll-out: nothing half-collected."""
        if self.num_timesteps >= self.next_checkpoint:
            self.run.checkpoint(self.model, self.episodes, self.wall())
            every = self.run.config.checkpoint_every
            self.next_checkpoint = (self.num_timesteps // every + 1) * every

    def _on_training_end(self) -> None:
        self.run.checkpoint(self.model, self.episodes, self.wall())
        self.bar.close()


class TrainingRun:
    """One run's folder (see the module docstring)."""

    def __init__(self, out: Path, config: TrainConfig) -> None:
        self.out = Path(out)
        self.config = config
        self.checkpoints = self.out / 'checkpoints'
        self.progress = self.out / 'progress.csv'

    # --- the folder --------------------------------------------------------------------------
    def check_config(self, resume: bool) -> None:
        """Write config.yaml, or on resume check it is the same run (``steps`` may grow)."""
        path = self.out / 'config.yaml'
        if resume and path.is_file():
            saved = load_yaml(type(self.config), path, 'config')
            if replace(saved, steps=self.config.steps) != self.config:
                raise ValueError(f'{path}: --resume with settings that differ from the run in '
                                 f'{self.out} (only --steps may change)')
        elif not resume and path.is_file():
            raise ValueError(f'{self.out}: holds a training run already; --resume it, or give '
                             'another --out')
        self.out.mkdir(parents=True, exist_ok=True)
        path.write_text(yaml.safe_dump(to_dict(self.config), sort_keys=False))

    def _checkpoint_metas(self) -> list[Path]:
        """The checkpoints' ``ppo_N.json``, oldest first."""
        metas = [p for p in self.checkpoints.glob('ppo_*.json')
                 if _CHECKPOINT_META.fullmatch(p.name)]
        return sorted(metas, key=lambda p: int(p.stem.split('_')[1]))

    def latest_checkpoint(self) -> tuple[Path, dict[str, Any]] | None:
        """The newest ``ppo_N.pt`` with its ``ppo_N.json``; an SB3 ``.zip`` is never loaded."""
        for meta in reversed(self._checkpoint_metas()):
            model = meta.with_suffix('.pt')
            if model.is_file():
                return model, _read_meta(meta)
        zips = sorted(self.checkpoints.glob('*.zip')) + sorted(self.out.glob('warm_start.zip'))
        if zips and not (self.out / 'warm_start.pt').is_file():
            raise ValueError(f'resume: {zips[0]} is an SB3 zip (pickled code, never loaded); '
                             f'this run folder has no weights-only state to resume from: '
                             'start a new run in another --out')
        return None

    def checkpoint(self, model: PPO, episodes: int, wall: float) -> None:
        self.checkpoints.mkdir(parents=True, exist_ok=True)
        steps = model.num_timesteps
        path = save_state(model, self.checkpoints / f'ppo_{steps}.pt')
        meta = {'timesteps': steps, 'episodes': episodes, 'wall_s': round(wall, 1)}
        path.with_suffix('.json').write_text(json.dumps(meta))
        for old in self._checkpoint_metas()[:-2]:
            old.with_suffix('.pt').unlink(missing_ok=True)
            old.unlink()
        self.plot()

    def episodes_logged(self) -> int:
        if not self.progress.is_file():
            return 0
        with self.progress.open(newline='') as stream:
            return sum(1 for _ in csv.DictReader(stream))

    def log_episode(self, row: dict[str, Any]) -> None:
        _append_row(self.progress, PROGRESS_FIELDS, row)

    def truncate_progress(self, timesteps: int) -> None:
        """Drop the episodes logged after the checkpoint a resume starts from."""
        if not self.progress.is_file():
            return
        with self.progress.open(newline='') as stream:
            rows = [r for r in csv.DictReader(stream) if int(r['timesteps']) <= timesteps]
        with self.progress.open('w', newline='') as stream:
            writer = csv.DictWriter(stream, PROGRESS_FIELDS)
            writer.writeheader()
            writer.writerows(rows)

    def warm_start_return(self) -> float | None:
        path = self.out / 'imitation.csv'
        if not path.is_file():
            return None
        with path.open(newline='') as stream:
            rows = list(csv.DictReader(stream))
        return float(rows[-1]['mean_return']) if rows else None

    def plot(self) -> Path | None:
        if self.episodes_logged() == 0:
            return None
        return plot_training_curve(self.progress, self.out / 'training_curve.png',
                                   self.warm_start_return())

    # --- the phases --------------------------------------------------------------------------
    def warm_start(self, model: PPO, venv: VecEnv) -> float:
        """Run the imitation warm start and save its model; returns its wall time."""
        start = time.perf_counter()
        path = self.out / 'imitation.csv'
        path.unlink(missing_ok=True)
        bar = tqdm(total=self.config.imitation.rounds + 1, desc='imitation', unit='round')

        def report(row: dict) -> None:
            _append_row(path, IMITATION_FIELDS, row)
            bar.update(1)
            bar.set_postfix(mean_return=f'{row["mean_return"]:.2f}')

        warm_start(model.policy, venv, self.config.imitation, self.config.ppo.gamma,
                   self.config.seed, report)
        bar.close()
        wall = time.perf_counter() - start
        save_state(model, self.out / 'warm_start.pt')
        (self.out / 'warm_start.json').write_text(json.dumps({'wall_s': round(wall, 1)}))
        return wall

    def export(self, model: PPO, wall: float, episodes: int) -> Path:
        """The actor as a weights-only policy file, with its provenance next to it."""
        actor = actor_state(model.policy.state_dict())
        cfg = self.config
        provenance = {
            'trained_by': ('spacegnc train joint_failure' if cfg.draws_failures
                           else f'spacegnc train {cfg.task}'),
            'seed': self.config.seed,
            'ppo_timesteps': int(model.num_timesteps),
            'ppo_episodes': episodes,
            'wall_time_s': round(wall, 1),
            'machine': f'{platform.machine()}, {os.cpu_count()} cores',
            'versions': {'stable_baselines3': str(stable_baselines3.__version__),
                         'torch': str(torch.__version__)},
            'config': to_dict(self.config),
        }
        if cfg.init_policy:
            provenance['init_policy_digest'] = load_policy(
                _resolve_policy(cfg.init_policy)).meta['digest']
        context = cfg.draws_failures and cfg.failure.observe
        meta = {'observation_size': observation_size(context),
                'action_size': int(model.action_space.shape[0]),
                'hidden': list(self.config.ppo.hidden), 'activation': 'tanh',
                'max_joint_rate': MAX_JOINT_RATE,
                'observation_layout': [block.name for block in observation_layout(context)],
                **provenance}
        path = save_policy(self.out / 'policy.pt', actor, meta)
        digest = torch.load(path, weights_only=True)['meta']['digest']
        (self.out / 'policy.yaml').write_text(yaml.safe_dump({**provenance, 'digest': digest},
                                                             sort_keys=False))
        self.plot()
        return path


def _read_meta(path: Path, keys: tuple[str, ...] = ('timesteps', 'episodes', 'wall_s')
               ) -> dict[str, Any]:
    """A checkpoint's JSON (plain numbers); a ValueError names the file when it is not."""
    try:
        meta = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ValueError(f'resume: {path}: not readable JSON ({exc})') from None
    for key in keys:
        value = meta.get(key) if isinstance(meta, dict) else None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
            raise ValueError(f'resume: {path}: {key} must be a number >= 0, got {value!r}')
    return meta


def train(config: TrainConfig, out: Path, resume: bool = False) -> Path:
    """Train (or go on training) in ``out``; returns the policy file."""
    run = TrainingRun(out, config)
    run.check_config(resume)
    # The environments step in their own processes; a second torch thread here only contends
    # with them during roll-outs, and the 3 x 300 updates are too small to gain from it.
    torch.set_num_threads(1)
    venv = make_venv(config)
    try:
        latest = run.latest_checkpoint() if resume else None
        model = new_model(config, venv)      # from the plain config, on a resume too
        if latest is not None:
            path, meta = latest
            load_state(model, path)
            venv.seed(config.seed + meta['timesteps'])     # new draws, not the first ones again
            run.truncate_progress(model.num_timesteps)
            wall_before = float(meta['wall_s'])
            print(f'resuming from {path} ({meta["timesteps"]} steps, {meta["episodes"]} '
                  'episodes)')
        elif resume and (out / 'warm_start.pt').is_file():
            load_state(model, out / 'warm_start.pt')
            wall_before = float(_read_meta(out / 'warm_start.json', ('wall_s',))['wall_s'])
            run.truncate_progress(0)
            print('resuming after the warm start')
        elif config.init_policy:
            run.truncate_progress(0)
            init_from_policy(model, config.init_policy)
            wall_before = 0.0
        else:
            run.truncate_progress(0)
            wall_before = run.warm_start(model, venv) if config.imitation.rounds else 0.0
        venv.set_attr('enabled', False)         # no expert labels during PPO
        log = TrainingLog(run, config.steps, wall_before)
        remaining = config.steps - model.num_timesteps
        if remaining > 0:
            model.learn(total_timesteps=remaining, callback=log, reset_num_timesteps=False)
            wall = log.wall()
        else:
            wall = wall_before
        return run.export(model, wall, run.episodes_logged())
    finally:
        venv.close()
