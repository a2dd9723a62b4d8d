"""The collision shield: silent unless a heard neighbour closes inside its radius, then a push
straight away from it that grows to ``gain`` at the collision distance, within the limits."""

import torch
from multi_agent_docking.core.observation import OBS_SCALE
from multi_agent_docking.core.policy import PolicyController, make_actor
from multi_agent_docking.core.shield import Shield

SHIELD = Shield()


def _obs(rel, rel_v):
    obs = torch.zeros(len(rel), 10, dtype=torch.float64)
    obs[:, 6:8] = torch.tensor(rel, dtype=torch.float64) * OBS_SCALE[6]
    obs[:, 8:10] = torch.tensor(rel_v, dtype=torch.float64) * OBS_SCALE[8]
    return obs


def test_far_or_separating_neighbours_leave_the_action_alone():
    action = torch.tensor([[0.3, -0.2, 0.1]] * 3, dtype=torch.float64)
    obs = _obs([(0.5, 0.0), (0.2, 0.0), (0.0, 0.2)], [(-0.01, 0.0), (0.01, 0.0), (0.0, 0.0)])
    assert torch.equal(SHIELD(obs, action), action)


def test_a_closing_neighbour_is_pushed_away_from_linearly_and_within_limits():
    action = torch.zeros(3, 3, dtype=torch.float64)
    rel = [(0.25, 0.0), (0.0, -0.15), (0.1, 0.0)]          # middle of the ramp, at, inside
    out = SHIELD(_obs(rel, [(-0.01, 0.0), (0.0, 0.01), (-0.01, 0.0)]), action)
    torch.testing.assert_close(out[0], torch.tensor([-0.25, 0.0, 0.0], dtype=torch.float64))
    torch.testing.assert_close(out[1], torch.tensor([0.0, 0.5, 0.0], dtype=torch.float64))
    torch.testing.assert_close(out[2], torch.tensor([-0.5, 0.0, 0.0], dtype=torch.float64))
    full = SHIELD(_obs([(0.1, 0.0)], [(-0.01, 0.0)]), torch.tensor([[-0.9, 0.0, 0.7]],
                                                                  dtype=torch.float64))
    torch.testing.assert_close(full, torch.tensor([[-1.0, 0.0, 0.7]], dtype=torch.float64))


def test_the_policy_controller_applies_it_per_agent():
    actors = [make_actor() for _ in range(3)]
    obs = _obs([(0.2, 0.0)] * 3, [(-0.01, 0.0)] * 3)[None]
    bare = PolicyController(actors)(obs)
    shielded = PolicyController(actors, SHIELD)(obs)
    torch.testing.assert_close(shielded, SHIELD(obs, bare))
    assert not torch.equal(shielded, bare)
