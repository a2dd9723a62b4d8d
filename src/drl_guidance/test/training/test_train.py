"""spacegnc train motion_sync on a tiny budget: what a run leaves, resume, and its refusals."""

from __future__ import annotations

import base64
import csv
import json
import pickle
import zipfile
from dataclasses import replace

import pytest
import torch
import yaml
from drl_guidance.core.policy import load_policy
from drl_guidance.training.command import default_config, load_config
from drl_guidance.training.config import ImitationConfig, PpoConfig, TrainConfig
from drl_guidance.training.run import train
from episode_loop.tasks.motion_sync import Randomisation
from spacegnc_util.core.dataclass_io import from_dict

TINY = TrainConfig(
    steps=192, n_envs=1, episode_duration=6.0, checkpoint_every=64,
    ppo=PpoConfig(n_steps=64, batch_size=32, n_epochs=1, hidden=(16, 16)),
    imitation=ImitationConfig(rounds=1, episodes_per_round=1, epochs=1))


def _episodes(out):
    with (out / 'progress.csv').open(newline='') as stream:
        return [(int(r['episode']), int(r['timesteps'])) for r in csv.DictReader(stream)]


def test_a_run_leaves_policy_log_curve_and_checkpoints(tmp_path):
    out = tmp_path / 'run'
    policy = load_policy(train(TINY, out))
    assert policy.meta['ppo_timesteps'] == 192 and policy.meta['seed'] == 0
    assert policy.meta['hidden'] == [16, 16] and policy.meta['observation_size'] == 33
    episodes = _episodes(out)
    assert [e for e, _ in episodes] == list(range(1, len(episodes) + 1))
    assert len(episodes) == 192 // 20       # 6 s episodes are 20 steps of 0.3 s
    assert (out / 'training_curve.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert len(list((out / 'checkpoints').glob('ppo_*.pt'))) == 2   # the two newest
    assert not list(out.rglob('*.zip'))        # no SB3 zip (cloudpickle) is ever written
    rounds = list(csv.DictReader((out / 'imitation.csv').open()))
    assert [r['roll_out'] for r in rounds] == ['baseline', 'policy']
    assert yaml.safe_load((out / 'policy.yaml').read_text())['config']['steps'] == 192


def test_resume_goes_on_from_the_newest_checkpoint_without_duplicates(tmp_path):
    out = tmp_path / 'run'
    train(TINY, out)
    before = _episodes(out)
    policy = load_policy(train(replace(TINY, steps=320), out, resume=True))
    assert policy.meta['ppo_timesteps'] == 320
    after = _episodes(out)
    assert after[:len(before)] == before
    assert [e for e, _ in after] == list(range(1, len(after) + 1))
    assert all(a[1] <= b[1] for a, b in zip(after, after[1:], strict=False))


class _CreatesFile:
    """Pickled code: unpickling it creates ``path`` (what a crafted checkpoint could do)."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, 'w'))


def crafted_sb3_zip(path, marker):
    """An SB3 checkpoint zip whose ``data`` holds a cloudpickled object creating ``marker``."""
    payload = base64.b64encode(pickle.dumps(_CreatesFile(marker))).decode()
    with zipfile.ZipFile(path, 'w') as archive:
        archive.writestr('data', json.dumps({'policy_class': {':type:': 'x',
                                                              ':serialized:': payload}}))
    return path


def test_the_crafted_zip_runs_its_code_when_sb3_loads_it(tmp_path):
    """The threat is real: SB3's loader runs the crafted zip's pickle."""
    from stable_baselines3.common.save_util import load_from_zip_file
    marker = tmp_path / 'pwned'
    try:
        load_from_zip_file(crafted_sb3_zip(tmp_path / 'ppo.zip', marker))
    except Exception:     # noqa: BLE001 - the zip is no model; the code ran before that
        pass
    assert marker.exists()


def test_resume_runs_no_code_from_a_crafted_checkpoint(tmp_path):
    """A crafted SB3 zip (and a warm_start.zip) newer than the run's own checkpoints is never
    loaded; a crafted ``ppo_N.pt`` holding pickled code is refused, and its code never runs."""
    out, marker = tmp_path / 'run', tmp_path / 'pwned'
    train(TINY, out)
    checkpoints = out / 'checkpoints'
    crafted_sb3_zip(checkpoints / 'ppo_999999.zip', marker)
    (checkpoints / 'ppo_999999.json').write_text(
        json.dumps({'timesteps': 999999, 'episodes': 1, 'wall_s': 1.0}))
    crafted_sb3_zip(out / 'warm_start.zip', marker)
    policy = load_policy(train(replace(TINY, steps=256), out, resume=True))
    assert policy.meta['ppo_timesteps'] == 256      # went on from its own ppo_192.pt
    assert not marker.exists()
    torch.save({'format': 'spacegnc-ppo-state/1', 'policy': _CreatesFile(marker)},
               checkpoints / 'ppo_999999.pt')
    with pytest.raises(ValueError, match=r'ppo_999999\.pt: not a weights-only model state'):
        train(replace(TINY, steps=320), out, resume=True)
    assert not marker.exists()


def test_a_run_folder_is_never_silently_mixed(tmp_path):
    out = tmp_path / 'run'
    train(TINY, out)
    with pytest.raises(ValueError, match='holds a training run already'):
        train(TINY, out)
    with pytest.raises(ValueError, match='only --steps may change'):
        train(replace(TINY, seed=1), out, resume=True)


def test_config_errors_name_the_field(tmp_path):
    with pytest.raises(ValueError, match=r'ppo\.gamma'):
        from_dict(TrainConfig, {'ppo': {'gamma': 1.5}})
    with pytest.raises(ValueError, match=r'imitation\.epoch: unknown key'):
        from_dict(TrainConfig, {'imitation': {'epoch': 3}})
    bad = tmp_path / 'bad.yaml'
    bad.write_text('steps: [1')
    with pytest.raises(ValueError, match='cannot read'):
        load_config(bad)


def test_the_shipped_config_is_the_default_widened_to_the_robustness_ranges():
    assert default_config().is_file()
    assert load_config(None) == replace(TrainConfig(), randomisation=Randomisation(
        omega_err_deg=(-0.5, 0.5), target_radius=(0.5, 1.5)))
