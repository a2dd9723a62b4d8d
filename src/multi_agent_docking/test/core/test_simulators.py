"""Both simulators against analytic solutions of the double integrator (eq. 1-2)."""

from dataclasses import replace

import numpy as np
import pytest
import torch
from multi_agent_docking.core.comm import PERFECT, draw_episode_noise
from multi_agent_docking.core.config import RewardConfig, TaskConfig
from multi_agent_docking.core.eval_sim import simulate
from multi_agent_docking.core.initial import InitialState, sample_initial
from multi_agent_docking.core.train_sim import TrainingSim

TASK = replace(TaskConfig(), steps=5, spin_deg=0.0, spin_range_deg=0.0)
ACTION = torch.tensor([[0.5, -1.0, 0.25], [1.0, 0.2, -0.5], [-0.3, 0.7, 1.0]],
                      dtype=torch.float64)


def _initial(seed=3) -> InitialState:
    return sample_initial(TASK, np.random.default_rng(seed), 1)


def _constant(obs):
    return ACTION.expand(obs.shape[0], -1, -1)


def test_eval_sim_matches_the_closed_form_under_constant_thrust():
    init = _initial()
    noise = draw_episode_noise(np.random.default_rng(0), TASK.steps)
    out = simulate(_constant, init, noise, TASK, PERFECT, record=True)
    t = TASK.steps * TASK.period
    accel = ACTION[:, :2].numpy() * TASK.max_force / init.mass[0][:, None]
    expected = init.position[0] + init.velocity[0] * t + 0.5 * accel * t * t
    np.testing.assert_allclose(out.trajectory[0, -1].numpy(), expected, atol=1e-12)
    fuel = np.abs(ACTION[:, :2].numpy()).sum(-1) * TASK.max_force * t
    np.testing.assert_allclose(out.fuel[0].numpy(), fuel, rtol=1e-12)
    assert int(out.cause[0]) == 3    # timeout: nobody docked in 5 s


def test_training_sim_is_semi_implicit_euler_with_the_paper_inertia():
    sim = TrainingSim(1, TASK, RewardConfig(), seed=1)
    r0, v0 = sim.position.clone(), sim.velocity.clone()
    th0, w0, m = sim.theta.clone(), sim.rate.clone(), sim.mass.clone()
    sim.step(ACTION[None].float())
    n, dt = TASK.substeps, TASK.dt
    accel = ACTION[:, :2].float() * TASK.max_force / m[0][:, None]
    # v_k = v0 + k a dt, r_n = r0 + sum_{k=1..n} v_k dt
    expected = r0[0] + n * v0[0] * dt + accel * dt * dt * n * (n + 1) / 2
    torch.testing.assert_close(sim.position[0], expected, atol=1e-6, rtol=0)
    alpha = ACTION[:, 2].float() * TASK.max_torque / (m[0] * 0.1 ** 2 / 6)
    torch.testing.assert_close(sim.rate[0], w0[0] + n * alpha * dt, atol=1e-6, rtol=0)
    expected_theta = th0[0] + n * w0[0] * dt + alpha * dt * dt * n * (n + 1) / 2
    torch.testing.assert_close(sim.theta[0], expected_theta, atol=1e-6, rtol=0)


@pytest.mark.parametrize('simulator', ['train', 'eval'])
def test_without_thrust_momentum_and_spin_are_conserved(simulator):
    def coast(obs):
        return torch.zeros(*obs.shape[:-1], 3, dtype=obs.dtype)

    if simulator == 'eval':
        init = _initial()
        out = simulate(coast, init, draw_episode_noise(np.random.default_rng(0), TASK.steps),
                       TASK, PERFECT, record=True)
        drift = init.position[0] + init.velocity[0] * TASK.steps
        np.testing.assert_allclose(out.trajectory[0, -1].numpy(), drift, atol=1e-12)
        assert float(out.fuel.sum()) == 0.0
    else:
        sim = TrainingSim(4, TASK, RewardConfig(), seed=2)
        momentum = (sim.mass[..., None] * sim.velocity).sum(1)
        spin = sim.rate.clone()
        for _ in range(TASK.steps):
            sim.step(torch.zeros(4, 3, 3))
        torch.testing.assert_close((sim.mass[..., None] * sim.velocity).sum(1), momentum)
        torch.testing.assert_close(sim.rate, spin)


def test_actions_are_clipped_to_the_thrust_limits():
    init = _initial()
    noise = draw_episode_noise(np.random.default_rng(0), TASK.steps)
    big = simulate(lambda o: 10 * _constant(o), init, noise, TASK, PERFECT)
    unit = simulate(lambda o: torch.sign(_constant(o)), init, noise, TASK, PERFECT)
    torch.testing.assert_close(big.fuel, unit.fuel)


def test_a_chaser_placed_on_its_port_docks_and_stays_attached():
    task = replace(TASK, steps=3, spin_deg=0.2)
    init = _initial()
    init = InitialState(np.array([[[0.2, -1.0], [-0.2, -1.0], [0.5692, -0.846]]]),
                        np.zeros((1, 3, 2)), np.zeros((1, 3)), np.zeros((1, 3)),
                        init.mass, np.radians([0.2]))
    out = simulate(lambda o: torch.zeros(*o.shape[:-1], 3, dtype=o.dtype), init,
                   draw_episode_noise(np.random.default_rng(0), task.steps), task, PERFECT)
    assert bool(out.success[0]) and out.docked.all()
    assert float(out.dock_time[0]) == pytest.approx(task.dt)


def test_training_sim_heard_noise_has_the_drawn_sigma_and_zero_means_the_truth():
    exact = TrainingSim(2000, TASK, RewardConfig(), seed=4)
    obs = exact.observation()
    # nearest neighbour as heard = the truth x eps in [0.95, 1.05]
    rel = exact.position[:, None] - exact.position[:, :, None]          # [b, i, j] = j - i
    dist = torch.linalg.vector_norm(rel, dim=-1) + torch.eye(3) * 1e9
    truth = rel.gather(2, dist.argmin(-1)[..., None, None].expand(-1, -1, 1, 2))[:, :, 0]
    ratio = obs[..., 6:8] / truth
    assert float(ratio.min()) >= 0.95 - 1e-6 and float(ratio.max()) <= 1.05 + 1e-6
    noisy = TrainingSim(2000, TASK, RewardConfig(), seed=4, heard_sigma=0.2)
    assert float(noisy.sigma.min()) >= 0.0 and float(noisy.sigma.max()) <= 0.2
    assert abs(float(noisy.sigma.mean()) - 0.1) < 0.01                  # U(0, 0.2)
    torch.testing.assert_close(noisy.position, exact.position)        # same initial draw
    error = noisy.observation()[..., 6:8] - truth
    # (the nearest heard agent may be another one; the spread still grows with the sigma)
    loud, quiet = noisy.sigma > 0.15, noisy.sigma < 0.05
    assert float(error[loud].std()) > 0.15
    assert float(error[quiet].std()) < 0.5 * float(error[loud].std())
