"""spacegnc train motion_sync killed mid-run: --resume goes on from the newest checkpoint and
the log holds every episode once; a crafted checkpoint zip dropped into the run folder never
runs its code."""

import base64
import csv
import json
import os
import pickle
import signal
import subprocess
import sys
import time
import zipfile

import yaml

TINY = {'steps': 1024, 'n_envs': 2, 'episode_duration': 6.0, 'checkpoint_every': 128,
        'ppo': {'n_steps': 64, 'batch_size': 64, 'n_epochs': 1, 'hidden': [16, 16]},
        'imitation': {'rounds': 1, 'episodes_per_round': 2, 'epochs': 1}}


class _CreatesFile:
    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, 'w'))


def _crafted_zip(path, marker):
    """An SB3 checkpoint zip whose cloudpickled ``data`` would create ``marker`` on load."""
    payload = base64.b64encode(pickle.dumps(_CreatesFile(marker))).decode()
    with zipfile.ZipFile(path, 'w') as archive:
        archive.writestr('data', json.dumps({'policy_class': {':serialized:': payload}}))


def _train(config, out, *extra):
    return [sys.executable, '-m', 'spacegnc.cli', 'train', 'motion_sync',
            '--config', str(config), '--out', str(out), *extra]


def test_a_killed_training_resumes_from_its_newest_checkpoint(tmp_path):
    config, out = tmp_path / 'tiny.yaml', tmp_path / 'run'
    config.write_text(yaml.safe_dump(TINY))
    process = subprocess.Popen(_train(config, out), stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 300.0
    while not list((out / 'checkpoints').glob('ppo_*.json')):
        assert process.poll() is None, process.stderr.read()
        assert time.monotonic() < deadline, 'no checkpoint within 300 s'
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGKILL)        # the trainer and its environment workers
    process.wait()
    assert not (out / 'policy.pt').exists()
    marker = tmp_path / 'pwned'          # what the crafted zip's pickle would create
    _crafted_zip(out / 'checkpoints' / 'ppo_999999.zip', marker)
    (out / 'checkpoints' / 'ppo_999999.json').write_text(
        '{"timesteps": 999999, "episodes": 1, "wall_s": 1.0}')
    done = subprocess.run(_train(config, out, '--resume'), capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert 'resuming from' in done.stdout
    with (out / 'progress.csv').open(newline='') as stream:
        rows = list(csv.DictReader(stream))
    assert [int(r['episode']) for r in rows] == list(range(1, len(rows) + 1))
    steps = [int(r['timesteps']) for r in rows]
    assert steps == sorted(steps) and steps[-1] <= 1024
    meta = yaml.safe_load((out / 'policy.yaml').read_text())
    assert meta['ppo_timesteps'] == 1024     # 8 roll-outs of 64 steps x 2 envs
    assert not marker.exists()
