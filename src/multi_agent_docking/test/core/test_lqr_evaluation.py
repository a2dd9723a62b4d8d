"""The LQR baseline docks, collision-agnostic; episodes depend on their seed only."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from multi_agent_docking.core.comm import PERFECT, CommConfig
from multi_agent_docking.core.config import TaskConfig
from multi_agent_docking.core.eval_sim import simulate
from multi_agent_docking.core.evaluation import draw_episodes, evaluate
from multi_agent_docking.core.lqr import LqrController, lqr_gain, plant_matrices

TASK = TaskConfig()


def test_lqr_closed_loop_is_stable_and_decoupled():
    a, b = plant_matrices(TASK)
    k = lqr_gain(TASK)
    assert np.abs(np.linalg.eigvals(a - b @ k)).max() < 1.0
    assert k[0, 1] == pytest.approx(0.0, abs=1e-12) and k[2, 0] == pytest.approx(0.0, abs=1e-12)


def test_lqr_docks_when_collisions_do_not_end_the_episode():
    rows = evaluate(LqrController(TASK), list(range(40)), TASK, PERFECT, spin_deg=0.0,
                    stop_on_collision=False)
    assert sum(r['success'] for r in rows) >= 36
    # collision-agnostic: most episodes have a close pass (paper: 86.8 % collide)
    assert sum(r['inter_collision'] for r in rows) >= 20


def test_an_episode_is_the_same_alone_and_in_a_batch():
    seeds = [11, 12, 13, 14]
    batch = evaluate(LqrController(TASK), seeds, TASK, CommConfig(), batch=4)
    alone = evaluate(LqrController(TASK), [13], TASK, CommConfig())
    # the same episode; batched matrix products may differ in the last bit
    numbers = {k: v for k, v in alone[0].items() if isinstance(v, float)}
    assert {k: batch[2][k] for k in numbers} == pytest.approx(numbers, rel=1e-12, abs=1e-15)
    assert {k: v for k, v in batch[2].items() if k not in numbers} == {
        k: v for k, v in alone[0].items() if k not in numbers}


def test_the_noise_reaches_the_observation_of_the_neighbour_only():
    task = replace(TASK, steps=2)
    init, noise = draw_episodes([np.random.default_rng(5)], task)
    seen = []

    def spy(obs):
        seen.append(obs.clone())
        return torch.zeros(*obs.shape[:-1], 3, dtype=obs.dtype)

    simulate(spy, init, noise, task, PERFECT)
    simulate(spy, init, noise, task, CommConfig(position_sigma=0.2))
    clean, noisy = seen[0], seen[2]
    torch.testing.assert_close(clean[..., :6], noisy[..., :6])
    assert (clean[..., 6:8] - noisy[..., 6:8]).abs().max() > 0.01
