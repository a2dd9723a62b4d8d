"""Policies others load, end to end: ``spacegnc policy export|import`` as a user runs them, and
the guidance node serving an ONNX file without torch, acting as the torch policy does."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from drl_guidance.core.policy import SHIPPED_POLICY, load_policy
from drl_guidance.core.selection import build_guidance, select_guidance
from drl_guidance.interop import _spaces_env
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.run import run_episode
from episode_loop.graph import EpisodeGraph, fresh_domain_id, write_episode_file
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from episodes import assert_same_episode, near_goal
from spacegnc.cli import main

#: Guidance steps the node's actions are compared over.
STEPS = 6

#: The child: the guidance node built on an episode file and an .onnx policy_file, stepping an
#: in-process episode with its own guidance law; prints its rates, then whether torch came in.
NODE = """
import json, sys
import rclpy
from drl_guidance.guidance_node import GuidanceNode
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
rclpy.init(args=['--ros-args', '-p', 'episode_file:=' + sys.argv[1],
                 '-p', 'policy_file:=' + sys.argv[2]])
node = GuidanceNode()
sim, rates = EpisodeSim(episode_setup(MotionSyncScenario())), []
for _ in range(int(sys.argv[3])):
    rates.append(node._guidance(sim.nav_state()).tolist())
    sim.step(rates[-1])
print(json.dumps(rates))
print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] == 'torch')[:3]))
node.destroy_node()
rclpy.try_shutdown()
"""


@pytest.fixture(scope='module')
def exported(tmp_path_factory):
    """The shipped policy exported by the command, as ONNX and as an SB3 zip."""
    out = tmp_path_factory.mktemp('export')
    assert main(['policy', 'export', 'ppo', '--onnx', str(out / 'ppo.onnx'),
                 '--sb3', str(out / 'ppo.zip')]) == 0
    return out


def test_the_guidance_node_serves_onnx_without_torch_and_acts_as_torch(exported, tmp_path):
    episode = write_episode_file(episode_setup(MotionSyncScenario()), tmp_path)
    env = {**os.environ, 'ROS_DOMAIN_ID': str(fresh_domain_id()),
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    done = subprocess.run([sys.executable, '-c', NODE, str(episode),
                           str(exported / 'ppo.onnx'), str(STEPS)],
                          capture_output=True, text=True, timeout=180, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    rates_line, torch_line = done.stdout.strip().splitlines()[-2:]
    assert json.loads(torch_line) == []
    setup = episode_setup(MotionSyncScenario())
    guidance = build_guidance(select_guidance(setup.guidance, 'ppo'))
    sim = EpisodeSim(setup)
    for node_rates in json.loads(rates_line):
        np.testing.assert_allclose(node_rates, guidance(sim.nav_state()), rtol=0, atol=1e-6)
        sim.step(np.asarray(node_rates))


def test_an_onnx_policy_gives_the_in_process_episode_in_the_graph(exported, tmp_path):
    """The graph serving the ONNX file reproduces the in-process ONNX episode (1e-9), which
    is the torch one to 1e-6 (``test_interop``)."""
    setup = episode_setup(near_goal())
    onnx_run = replace(setup, guidance=select_guidance(setup.guidance,
                                                       str(exported / 'ppo.onnx')))
    reference = run_episode(setup, build_guidance(onnx_run.guidance))
    # 480 s: the property is equality, not time; under a load average of 14 on 2 cores one
    # run of this file failed here (cause not kept) while three passed in 50-90 s.
    outcome = EpisodeGraph(onnx_run, tmp_path).run(timeout=480.0)
    assert_same_episode(outcome, reference, samples=150)
    assert 'ppo.onnx' in outcome.logs['guidance']


def test_the_sb3_export_imports_back_to_the_same_actions(exported, tmp_path, capsys):
    assert main(['policy', 'import', str(exported / 'ppo.zip'), str(tmp_path / 'back.pt')]) == 0
    back, shipped = load_policy(tmp_path / 'back.pt'), load_policy(SHIPPED_POLICY)
    obs = np.random.default_rng(3).standard_normal((32, 33)).astype(np.float32)
    for o in obs:
        np.testing.assert_array_equal(back.act(o), shipped.act(o))
    assert 'wrote' in capsys.readouterr().out


def test_importing_a_model_of_another_observation_is_exit_2_naming_the_field(tmp_path, capsys):
    from stable_baselines3 import PPO

    PPO('MlpPolicy', _spaces_env(12, 7), device='cpu').save(tmp_path / 'other.zip')
    assert main(['policy', 'import', str(tmp_path / 'other.zip'), str(tmp_path / 'x.pt')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'observation_space' in err[0] and '(33,)' in err[0], err
    assert not (tmp_path / 'x.pt').exists()


def test_export_without_an_output_is_exit_2(capsys):
    assert main(['policy', 'export', 'ppo']) == 2
    assert '--onnx' in capsys.readouterr().err
