"""Ports, docking criteria (Table I), observation layout and the reward terms of eq. (3)-(4)."""

import math

import pytest
import torch
from multi_agent_docking.core.config import PORTS_0, RewardConfig, TaskConfig
from multi_agent_docking.core.geometry import docking_ok, pair_distances, ports
from multi_agent_docking.core.observation import OBS_SCALE, broadcast, build_observation
from multi_agent_docking.core.reward import penalty_shape, reward_terms, total_reward

TASK = TaskConfig()


def test_ports_rotate_with_the_target_on_the_1_02_m_circle():
    theta = torch.tensor([0.0, 0.7])
    omega = torch.tensor([0.0, 0.01])
    p, v = ports(theta, omega)
    torch.testing.assert_close(p[0], torch.tensor(PORTS_0))
    torch.testing.assert_close(torch.linalg.vector_norm(p, dim=-1),
                               torch.linalg.vector_norm(torch.tensor(PORTS_0), dim=-1)
                               .expand(2, 3))
    assert torch.allclose(torch.linalg.vector_norm(p, dim=-1), torch.tensor(1.02), atol=1e-3)
    torch.testing.assert_close((p[1] * v[1]).sum(-1), torch.zeros(3), atol=1e-7, rtol=0)
    torch.testing.assert_close(torch.linalg.vector_norm(v[1], dim=-1),
                               0.01 * torch.linalg.vector_norm(p[1], dim=-1))


def _dock(offset=(0.0, 0.0), closing=0.0, lateral=0.0, dtheta=0.0):
    """Agent 0 relative to its port at t = 0: offset (m), closing and lateral speeds (m/s)."""
    p, v = ports(torch.zeros(1), torch.zeros(1))
    inward = -p[0, 0] / torch.linalg.vector_norm(p[0, 0])
    tangent = torch.stack((-inward[1], inward[0]))
    pos, vel = p.clone(), v.clone()
    pos[0, 0] += torch.tensor(offset)
    vel[0, 0] += closing * inward + lateral * tangent
    theta = torch.zeros(1, 3)
    theta[0, 0] = dtheta
    return bool(docking_ok(pos, vel, theta, p, v, torch.zeros(1), TASK)[0, 0])


@pytest.mark.parametrize(('kwargs', 'ok'), [
    ({}, True),
    ({'offset': (0.019, 0.0)}, True),
    ({'offset': (0.0, 0.021)}, False),
    ({'closing': 0.099}, True),
    ({'closing': 0.101}, False),
    ({'closing': -0.5}, True),         # moving away is not an approach
    ({'lateral': 0.019}, True),
    ({'lateral': -0.021}, False),
    ({'dtheta': math.radians(4.9)}, True),
    ({'dtheta': math.radians(-5.1)}, False),
])
def test_docking_criteria_of_table_i(kwargs, ok):
    assert _dock(**kwargs) is ok


def test_observation_layout_scales_and_nearest_agent():
    pos = torch.tensor([[[0.0, -3.0], [0.3, -3.0], [1.0, -3.0]]])
    vel = torch.tensor([[[0.01, 0.0], [0.0, 0.02], [0.0, 0.0]]])
    theta, rate = torch.tensor([[0.1, 0.0, 0.0]]), torch.tensor([[0.02, 0.0, 0.0]])
    p, v = ports(torch.zeros(1), torch.zeros(1))
    eps = torch.ones(1, 3, 4)
    obs = build_observation(pos, vel, theta, rate, p, v, torch.zeros(1), broadcast(pos),
                            broadcast(vel), eps)
    scale = torch.tensor(OBS_SCALE)
    raw = obs[0] / scale
    torch.testing.assert_close(raw[0, :2], p[0, 0] - pos[0, 0])
    torch.testing.assert_close(raw[0, 2:4], -vel[0, 0])
    assert raw[0, 4] == pytest.approx(-0.1) and raw[0, 5] == pytest.approx(0.02)
    torch.testing.assert_close(raw[0, 6:8], torch.tensor([0.3, 0.0]))     # nearest: agent 1
    torch.testing.assert_close(raw[2, 6:8], torch.tensor([-0.7, 0.0]))    # nearest: agent 1
    torch.testing.assert_close(raw[0, 8:10], torch.tensor([-0.01, 0.02]))
    doubled = build_observation(pos, vel, theta, rate, p, v, torch.zeros(1), broadcast(pos),
                                broadcast(vel), 2 * eps)
    torch.testing.assert_close(doubled[..., 6:], 2 * obs[..., 6:])
    torch.testing.assert_close(doubled[..., :6], obs[..., :6])


def test_penalty_shape_is_smooth_between_hard_and_soft_radii():
    d = torch.tensor([0.1, 0.15, 0.175, 0.2, 0.3])
    torch.testing.assert_close(penalty_shape(d, 0.15, 0.2),
                               torch.tensor([1.0, 1.0, math.sin(math.pi / 4), 0.0, 0.0]))


def _terms(rel=(0.0, 0.0), rel_v=(0.0, 0.0), dtheta=0.0, action=(0.0, 0.0, 0.0),
           centre=1.02, pair=1.0, docked=False):
    pairs = torch.full((1, 3, 3), pair)
    pairs[0].fill_diagonal_(math.inf)
    return reward_terms(torch.tensor([[rel] * 3]), torch.tensor([[rel_v] * 3]),
                        torch.full((1, 3), dtheta), torch.tensor([[action] * 3]),
                        torch.full((1, 3), centre), pairs, torch.full((1, 3), docked),
                        RewardConfig())


def test_reward_terms_with_table_v_weights():
    at_port = _terms()
    assert float(total_reward(at_port, torch.ones(1, 3, dtype=torch.bool))[0, 0]) == 1.5
    t = _terms(rel=(0.5, 0.0), rel_v=(0.1, 0.0), dtheta=0.2, action=(0.005, 0.0, 5e-5))
    assert float(t['position'][0, 0]) == pytest.approx(-0.25)
    assert float(t['velocity'][0, 0]) == pytest.approx(-200 * 0.01)
    assert float(t['angle'][0, 0]) == pytest.approx(-0.5 * 0.04)
    assert float(t['fuel'][0, 0]) == pytest.approx(-100 * (0.005 ** 2 + 5e-5 ** 2))
    assert float(t['incentive'][0, 0]) == 0.5
    assert float(_terms(rel=(1.5, 0.0))['incentive'][0, 0]) == 0.0
    assert float(_terms(docked=True)['dock_bonus'][0, 0]) == 600.0
    assert float(_terms(centre=0.85)['target_collision'][0, 0]) == -25.0
    # two neighbours inside the hard radius: 2 x C_inter
    assert float(_terms(pair=0.1)['inter_collision'][0, 0]) == -2.0
    inactive = total_reward(t, torch.zeros(1, 3, dtype=torch.bool))
    assert float(inactive.abs().sum()) == 0.0


def test_l1_fuel_term_is_table_xii_fuel_of_the_step():
    """-W (|f_x| + |f_y|) period: the fuel table's integral, torque excluded, 0 by default."""
    action = torch.tensor([[[0.005, -0.002, 5e-5]] * 3])
    args = (torch.zeros(1, 3, 2), torch.zeros(1, 3, 2), torch.zeros(1, 3), action,
            torch.full((1, 3), 1.02), torch.full((1, 3, 3), math.inf),
            torch.zeros(1, 3, dtype=torch.bool))
    assert float(reward_terms(*args, RewardConfig())['fuel_l1'].abs().sum()) == 0.0
    terms = reward_terms(*args, RewardConfig(fuel_l1=1000.0), period=0.5)
    torch.testing.assert_close(terms['fuel_l1'], torch.full((1, 3), -1000.0 * 0.007 * 0.5))
    with pytest.raises(ValueError, match='fuel_l1'):
        RewardConfig(fuel_l1=-1.0)


def test_pair_distances_ignore_self():
    d = pair_distances(torch.tensor([[[0.0, 0.0], [3.0, 4.0], [0.0, 1.0]]]))
    assert d[0, 0, 0] == math.inf and float(d[0, 0, 1]) == 5.0 and float(d[0, 0, 2]) == 1.0
