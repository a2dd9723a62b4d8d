"""A tiny MAPPO run executes, checkpoints, resumes and exports loadable actors."""

import csv
import math

import pytest
import torch
from multi_agent_docking.core.config import TaskConfig, stage_at
from multi_agent_docking.core.policy import PolicyController, load_actor
from multi_agent_docking.env import DockingEnv
from multi_agent_docking.training import (
    DOCKED_INDEX,
    NEIGHBOUR_SLICE,
    TrainConfig,
    build_networks,
    export_actors,
    mean_fuel,
    stage_reward,
    train,
)

TINY = dict(envs=8, steps_per_update=16, epochs=1, minibatch=64, eval_every=1, eval_episodes=4,
            bc_steps=5)


def _rows(path):
    with path.open() as stream:
        return list(csv.DictReader(stream))


def test_tiny_run_checkpoints_and_resumes(tmp_path):
    folder = train(TrainConfig(frames=256, **TINY), tmp_path, progress=False)
    first = _rows(tmp_path / 'log.csv')
    assert [r['frames'] for r in first] == ['128', '256']
    assert (tmp_path / 'checkpoint.pt').is_file() and (folder / 'curve.png').is_file()
    actors = [load_actor(folder / f'actor_{i}.pt') for i in range(3)]
    train(TrainConfig(frames=384, **TINY), tmp_path, resume=True, progress=False)
    resumed = _rows(tmp_path / 'log.csv')
    assert [r['update'] for r in resumed] == ['1', '2', '3']
    assert resumed[:2] == first
    state = torch.load(tmp_path / 'checkpoint.pt', weights_only=True)
    assert state['frames'] == 384
    changed = [load_actor(folder / f'actor_{i}.pt') for i in range(3)]
    assert any(not torch.equal(a[0].weight, b[0].weight)
               for a, b in zip(actors, changed, strict=True))


def test_exported_actors_act_as_the_trained_distribution_centre():
    policy, _ = build_networks()
    env = DockingEnv(5, TaskConfig(), stage_at(0.0).reward, 0)
    td = env.reset()
    with torch.no_grad():
        out = policy.module[0](td.clone())
    expected = torch.tanh(out['agents', 'loc'])
    actions = PolicyController(export_actors(policy))(td['agents', 'observation'])
    torch.testing.assert_close(actions, expected)


def test_actors_are_not_shared_and_each_agent_has_its_own_central_value():
    policy, critic = build_networks()
    a, b, _ = export_actors(policy)
    assert not torch.equal(a[0].weight, b[0].weight)
    env = DockingEnv(4, TaskConfig(), stage_at(0.0).reward, 0)
    td = env.reset()
    values = critic(td)['agents', 'state_value']
    assert not torch.allclose(values[:, 0], values[:, 1])
    # centralised: agent 0's value changes when only agent 2's state does
    td2 = td.clone()
    td2['agents', 'state'][:, 2] += 1.0
    assert not torch.allclose(critic(td2)['agents', 'state_value'][:, 0], values[:, 0])


def test_curriculum_schedule_options():
    from multi_agent_docking.core.config import stage_for
    assert [stage_for(f, 100, (10, 20, 30, 40)).number for f in (0, 9, 10, 35, 99)] == [
        1, 1, 2, 4, 4]
    assert stage_for(59, 100).number == 2 and stage_for(55, 100).number == 1
    with pytest.raises(ValueError, match='stage_ends'):
        TrainConfig(stage_ends=(3, 2, 1, 0))
    with pytest.raises(ValueError, match='learning_rates'):
        TrainConfig(learning_rates=(1e-4, 0.0, 1e-4, 1e-4))


def test_fine_tuning_starts_from_a_policy_folder_and_the_critic_warms_up_first(tmp_path):
    source = train(TrainConfig(frames=128, **TINY), tmp_path / 'a', progress=False)
    start = [load_actor(source / f'actor_{i}.pt') for i in range(3)]
    tuned = dict(TINY, init=str(source), critic_warmup=1, heard_noise=0.2, action_penalty=3e3)
    warm = train(TrainConfig(frames=128, **tuned), tmp_path / 'b', progress=False)
    for a, b in zip(start, [load_actor(warm / f'actor_{i}.pt') for i in range(3)], strict=True):
        assert torch.equal(a[0].weight, b[0].weight)        # update 1: only the critic moved
    moved = train(TrainConfig(frames=256, **tuned), tmp_path / 'b', resume=True, progress=False)
    assert any(not torch.equal(a[0].weight, b[0].weight)
               for a, b in zip(start, [load_actor(moved / f'actor_{i}.pt') for i in range(3)],
                               strict=True))


def test_fine_tuning_options_are_checked_and_applied():
    with pytest.raises(ValueError, match='init'):
        TrainConfig(init='no/such/folder')
    with pytest.raises(ValueError, match='heard_noise'):
        TrainConfig(heard_noise=-0.1)
    stage = stage_at(1.0)
    assert stage_reward(stage, TrainConfig()) == stage.reward
    assert stage_reward(stage, TrainConfig(action_penalty=3e3)).p_action == 3e3


def test_fuel_options_are_checked_and_reach_the_reward():
    for name in ('fuel_l1', 'mean_fuel_l1', 'fuel_clearance'):
        with pytest.raises(ValueError, match=name):
            TrainConfig(**{name: -1.0})
    stage = stage_at(1.0)
    assert stage_reward(stage, TrainConfig(fuel_l1=500.0)).fuel_l1 == 500.0
    assert stage_reward(stage, TrainConfig(fuel_l1=500.0, action_penalty=3e3)).p_action == 3e3


def test_mean_fuel_is_the_deterministic_command_of_the_undocked_agents():
    policy, _ = build_networks()
    env = DockingEnv(6, TaskConfig(), stage_at(0.0).reward, 0)
    td = env.reset()
    mu = PolicyController(export_actors(policy))(td['agents', 'observation'])
    fuel = mu[..., :2].abs().sum(-1)
    torch.testing.assert_close(mean_fuel(policy, td), fuel.mean())
    td['agents', 'state'][:, 0, DOCKED_INDEX] = 1.0          # agent 0 docked: not counted
    torch.testing.assert_close(mean_fuel(policy, td), fuel[:, 1:].mean())
    # agent 1 hears its nearest neighbour 1 cm away: inside a 0.1 m clearance, not counted
    near = td.clone()
    near['agents', 'observation'][:, 1, NEIGHBOUR_SLICE] = torch.tensor([0.01, 0.0])
    mu_near = PolicyController(export_actors(policy))(near['agents', 'observation'])
    torch.testing.assert_close(mean_fuel(policy, near, clearance=0.1),
                               mu_near[:, 2, :2].abs().sum(-1).mean())
    # its gradient lowers the deterministic command (what the deployed actor flies)
    optimiser = torch.optim.SGD(policy.parameters(), lr=1e-3)
    before = float(mean_fuel(policy, td))
    for _ in range(3):
        optimiser.zero_grad()
        mean_fuel(policy, td).backward()
        optimiser.step()
    assert float(mean_fuel(policy, td)) < before


def test_a_run_with_the_fuel_terms_logs_the_evaluation_fuel(tmp_path):
    train(TrainConfig(frames=128, fuel_l1=1000.0, mean_fuel_l1=0.1, **TINY), tmp_path,
          progress=False)
    row = _rows(tmp_path / 'log.csv')[-1]
    fuel = float(row['eval_fuel'])         # N s per chaser over the docked episodes; nan: none
    assert math.isnan(fuel) if float(row['eval_success']) == 0.0 else fuel > 0.0
