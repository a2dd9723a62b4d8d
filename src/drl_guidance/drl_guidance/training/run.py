"""A training run in a folder: warm start, PPO with checkpoints, resume, log, curve, policy file.

The folder holds everything a run needs to go on after a kill and everything it produced::

    config.yaml            the TrainConfig (a resume must match it, ``steps`` aside)
    imitation.csv          the warm start's rounds
    warm_start.zip         the SB3 model after the warm start (a resume skips the warm start)
    checkpoints/ppo_N.zip  every ``checkpoint_every`` steps (the two newest are kept), and
    checkpoints/ppo_N.json its steps, episodes and accumulated wall time
    progress.csv           one row per finished PPO episode, appended as they end
    training_curve.png     episode return against episodes
    policy.pt, policy.yaml the actor (weights only) and its provenance, at the end
"""

from __future__ import annotations

import csv
import json
import os
import platform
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

from ..core.observation import MAX_JOINT_RATE, OBSERVATION_LAYOUT, OBSERVATION_SIZE
from ..core.policy import save_policy
from ..env import MotionSyncEnv
from .config import TrainConfig
from .curve import plot_training_curve
from .imitation import ExpertLabels, warm_start

PROGRESS_FIELDS = ('episode', 'timesteps', 'return', 'length', 'final_inside', 'wall_s')
IMITATION_FIELDS = ('round', 'roll_out', 'samples', 'actor_mse', 'critic_mse', 'mean_return')


def _append_row(path: Path, fields: tuple[str, ...], row: dict[str, Any]) -> None:
    """One CSV row (absent fields empty), the header first when the file is new."""
    new = not path.is_file()
    with path.open('a', newline='') as stream:
        writer = csv.DictWriter(stream, fields, restval='')
        if new:
            writer.writeheader()
        writer.writerow(row)


def make_venv(config: TrainConfig) -> VecEnv:
    """``n_envs`` MotionSync-v0 environments, one process each (one in-process when 1)."""
    return make_vec_env(
        MotionSyncEnv, n_envs=config.n_envs, seed=config.seed, wrapper_class=ExpertLabels,
        env_kwargs={'randomisation': config.randomisation,
                    'duration': config.episode_duration},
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
            saved = load_yaml(TrainConfig, path, 'config')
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
        return sorted(self.checkpoints.glob('ppo_*.json'),
                      key=lambda p: int(p.stem.split('_')[1]))

    def latest_checkpoint(self) -> tuple[Path, dict[str, Any]] | None:
        for meta in reversed(self._checkpoint_metas()):
            model = meta.with_suffix('.zip')
            if model.is_file():
                return model, json.loads(meta.read_text())
        return None

    def checkpoint(self, model: PPO, episodes: int, wall: float) -> None:
        self.checkpoints.mkdir(parents=True, exist_ok=True)
        steps = model.num_timesteps
        path = self.checkpoints / f'ppo_{steps}.zip'
        model.save(path)
        meta = {'timesteps': steps, 'episodes': episodes, 'wall_s': round(wall, 1)}
        path.with_suffix('.json').write_text(json.dumps(meta))
        for old in self._checkpoint_metas()[:-2]:
            old.with_suffix('.zip').unlink(missing_ok=True)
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
        model.save(self.out / 'warm_start.zip')
        (self.out / 'warm_start.json').write_text(json.dumps({'wall_s': round(wall, 1)}))
        return wall

    def export(self, model: PPO, wall: float, episodes: int) -> Path:
        """The actor as a weights-only policy file, with its provenance next to it."""
        state = model.policy.state_dict()
        actor = {key.removeprefix('mlp_extractor.'): value for key, value in state.items()
                 if key.startswith(('mlp_extractor.policy_net.', 'action_net.'))}
        provenance = {
            'trained_by': 'spacegnc train motion_sync',
            'seed': self.config.seed,
            'ppo_timesteps': int(model.num_timesteps),
            'ppo_episodes': episodes,
            'wall_time_s': round(wall, 1),
            'machine': f'{platform.machine()}, {os.cpu_count()} cores',
            'versions': {'stable_baselines3': str(stable_baselines3.__version__),
                         'torch': str(torch.__version__)},
            'config': to_dict(self.config),
        }
        meta = {'observation_size': OBSERVATION_SIZE,
                'action_size': int(model.action_space.shape[0]),
                'hidden': list(self.config.ppo.hidden), 'activation': 'tanh',
                'max_joint_rate': MAX_JOINT_RATE,
                'observation_layout': [block.name for block in OBSERVATION_LAYOUT],
                **provenance}
        path = save_policy(self.out / 'policy.pt', actor, meta)
        (self.out / 'policy.yaml').write_text(yaml.safe_dump(provenance, sort_keys=False))
        self.plot()
        return path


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
        if latest is not None:
            path, meta = latest
            model = PPO.load(path, env=venv, device='cpu')
            venv.seed(config.seed + meta['timesteps'])     # new draws, not the first ones again
            run.truncate_progress(meta['timesteps'])
            wall_before = float(meta['wall_s'])
            print(f'resuming from {path} ({meta["timesteps"]} steps, {meta["episodes"]} '
                  'episodes)')
        elif resume and (out / 'warm_start.zip').is_file():
            model = PPO.load(out / 'warm_start.zip', env=venv, device='cpu')
            wall_before = json.loads((out / 'warm_start.json').read_text())['wall_s']
            run.truncate_progress(0)
            print('resuming after the warm start')
        else:
            model = new_model(config, venv)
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
