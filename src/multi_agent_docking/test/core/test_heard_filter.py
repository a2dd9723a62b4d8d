"""The receiver's Kalman filter of what it hears: a pass-through on perfect links, a few cm at
Table XI's 0.2 m, the same estimate for an entry alone or in a batch, and in the episode."""

from dataclasses import replace

import numpy as np
import torch
from multi_agent_docking.core.comm import PERFECT, CommConfig
from multi_agent_docking.core.config import TaskConfig
from multi_agent_docking.core.eval_sim import simulate
from multi_agent_docking.core.evaluation import draw_episodes
from multi_agent_docking.core.heard_filter import HeardFilter

TASK = TaskConfig()
NOISY = replace(CommConfig(), position_sigma=0.2)


def _track(batch: int, steps: int, seed: int = 0):
    """Constant-velocity senders and what a 0.2 m / 0.005 m/s link makes of them."""
    gen = torch.Generator().manual_seed(seed)
    p0 = torch.rand(batch, 3, 3, 2, generator=gen, dtype=torch.float64) * 4 - 2
    v = (torch.rand(batch, 3, 3, 2, generator=gen, dtype=torch.float64) - 0.5) * 0.02
    for k in range(steps):
        truth = p0 + k * TASK.period * v
        yield (truth, v, truth + 0.2 * torch.randn(truth.shape, generator=gen,
                                                   dtype=torch.float64),
               v + 0.005 * torch.randn(v.shape, generator=gen, dtype=torch.float64))


def test_perfect_links_pass_through():
    listen = HeardFilter(PERFECT, TASK)
    p, v = torch.rand(2, 3, 3, 2), torch.rand(2, 3, 3, 2)
    for _ in range(3):
        assert listen(p, v) == (p, v)


def test_at_0_2_m_the_estimate_is_within_a_few_centimetres():
    listen = HeardFilter(replace(NOISY, delay=0.0), TASK)
    raw, filtered = [], []
    for k, (truth, _, p, v) in enumerate(_track(200, 60)):
        estimate, _ = listen(p, v)
        if k >= 30:
            raw.append(p - truth)
            filtered.append(estimate - truth)
    raw, filtered = torch.stack(raw), torch.stack(filtered)
    assert 0.19 < float(raw.std()) < 0.21
    assert float(filtered.pow(2).mean().sqrt()) < 0.06
    assert abs(float(filtered.mean())) < 0.01


def test_the_estimate_predicts_over_the_link_delay():
    listen = HeardFilter(PERFECT.__class__(velocity_sigma=1e-6, position_sigma=1e-6, delay=0.2,
                                           position_quantization=0.0,
                                           velocity_quantization=0.0), TASK)
    p, v = torch.zeros(1, 3, 3, 2, dtype=torch.float64), torch.full((1, 3, 3, 2), 0.01,
                                                                     dtype=torch.float64)
    estimate, velocity = listen(p, v)
    torch.testing.assert_close(estimate, p + 0.2 * v)
    torch.testing.assert_close(velocity, v)


def test_an_entry_alone_is_filtered_as_in_the_batch():
    batch, alone = HeardFilter(NOISY, TASK), HeardFilter(NOISY, TASK)
    for _, _, p, v in _track(50, 20, seed=3):
        together = batch(p, v)
        single = alone(p[7:8, 1:2, 2:3], v[7:8, 1:2, 2:3])
    assert torch.equal(together[0][7:8, 1:2, 2:3], single[0])
    assert torch.equal(together[1][7:8, 1:2, 2:3], single[1])


def test_in_the_episode_the_agents_see_the_filtered_neighbour():
    task = replace(TASK, steps=40)
    init, noise = draw_episodes([np.random.default_rng(s) for s in range(20)], task)
    seen = {True: [], False: []}
    for on in seen:
        def spy(obs, on=on):
            seen[on].append(obs.clone())
            return torch.zeros(*obs.shape[:-1], 3, dtype=obs.dtype)
        simulate(spy, init, noise, task, NOISY, heard_filter=on)
        simulate(spy, init, noise, task, PERFECT, heard_filter=on)
    # coasting, every run flies the same paths: 40 noisy observations, then 40 exact ones
    filtered, exact = torch.stack(seen[True][:40]), torch.stack(seen[True][40:])
    raw = torch.stack(seen[False][:40])
    assert torch.equal(filtered[..., :6], raw[..., :6])          # own states: as they are
    torch.testing.assert_close(exact, torch.stack(seen[False][40:]))
    late = slice(20, None)
    assert float((filtered - exact)[late, ..., 6:8].abs().mean()) < 0.4 * float(
        (raw - exact)[late, ..., 6:8].abs().mean())
