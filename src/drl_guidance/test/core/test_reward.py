"""The artificial-potential-field reward (paper 001 eq. (9)-(11)), hand-computed values."""

import pytest
from drl_guidance.core.reward import apf_potential, apf_reward
from episode_loop.core.pose_errors import PoseErrors


def test_potential_is_eq_9_in_metres_and_radians():
    assert apf_potential(PoseErrors(0.0, 0.0, 0.0, 0.0)) == pytest.approx(30.0)
    errors = PoseErrors(along=0.3, across=0.4, attitude=0.5, position=0.5)
    assert apf_potential(errors) == pytest.approx(-0.5 + 10 / 1.3 + 10 / 1.4 + 10 / 1.5)


def test_moving_closer_raises_the_potential():
    far = PoseErrors(along=0.3, across=0.4, attitude=0.2, position=0.5)
    near = PoseErrors(along=0.24, across=0.32, attitude=0.1, position=0.4)
    terms = apf_reward(apf_potential(far), apf_potential(near), inside=False)
    assert terms['potential'] > 0.0
    assert terms['potential'] == pytest.approx(apf_potential(near) - apf_potential(far))


def test_a_decrease_counts_one_and_a_half_times_and_outside_costs_one_200th():
    terms = apf_reward(2.0, 1.0, inside=False)
    assert terms == pytest.approx({'potential': -1.5, 'inside_bonus': 0.0,
                                   'time_penalty': -0.005})
    assert sum(terms.values()) == pytest.approx(-1.505)


def test_inside_earns_the_bonus_and_no_penalty():
    terms = apf_reward(1.0, 1.2, inside=True)
    assert terms == pytest.approx({'potential': 0.2, 'inside_bonus': 0.01, 'time_penalty': 0.0})
    assert sum(apf_reward(1.0, 1.0, inside=True).values()) == pytest.approx(0.01)
