"""The capture guidance: distance rates against finite differences, the CBF filter's
constraints, and the filter keeping a collision-blind law clear where it collides without."""

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
from drl_guidance.core.capture import CaptureGeometry, ResolvedRateConfig, ResolvedRateGuidance
from drl_guidance.core.safety_filter import (
    FilteredGuidance,
    SafetyFilter,
    SafetyFilterConfig,
)
from episode_loop.core.nav_state import NavState
from episode_loop.tasks.capture import paper_case
from episode_loop.tasks.capture_episode import CaptureSim, run_capture
from space_manipulator_dynamics.core.collision import BoxObstacle

#: The body straight in link 3's sweep when joint 2 turns down (see test_capture).
IN_THE_WAY = replace(paper_case('cooperative_flying'), target_com=(0.9, 0.0, 0.4),
                     target_attitude_deg=(0.0, 0.0, 0.0), grasp_point=(0.9, 0.0, 0.75),
                     body=BoxObstacle('body', (0.4, 0.4, 0.4)),
                     array=BoxObstacle('array', (0.02, 0.4, 0.4), (0.0, -0.5, 0.0)))


def swing_down(nav: NavState) -> np.ndarray:
    return np.array([0.0, -0.5 if nav.t < 2.5 else 0.0, 0.0])


#: The joint rates whose distance rates the finite-difference tests check.
RATES = np.array([0.2, -0.3, 0.1])


def moving_state(case: str, steps: int):
    """A paper case's navigation state after ``steps`` steps, its geometry and their read."""
    scenario = paper_case(case)
    sim = CaptureSim(scenario)
    for _ in range(steps):
        sim.step(np.array([-0.3, -0.4, 0.3]))
    nav = sim.nav_state()
    geometry = CaptureGeometry(scenario)
    return nav, geometry, geometry.at(nav)


def test_distance_rates_match_finite_differences():
    nav, geometry, state = moving_state('noncooperative_flying', 30)
    rates = RATES
    h = 1e-6
    # joints moved by h * rates, the target moved by h along its twist
    q = nav.q.copy()
    q[7:] += h * rates
    # the goal frame (rigid with the target) moved along its world twist [v, w]
    goal = pin.SE3(pin.exp3(h * nav.goal_twist[3:]) @ nav.goal.rotation,
                   nav.goal.translation + h * nav.goal_twist[:3])
    moved = NavState(nav.t + h, q, nav.v, goal, nav.goal_twist)
    geometry.forget()
    later = geometry.at(moved).distances.distance
    predicted = state.gradient @ rates + state.drift
    np.testing.assert_allclose((later - state.distances.distance) / h, predicted, atol=2e-4)


def test_free_floating_rates_count_the_base_reaction():
    """Free floating, the base moves ``-M_bb^-1 M_bm u`` with the arm (zero momentum): the
    link-target distances and the ee move as the generalised Jacobian says."""
    nav, geometry, state = moving_state('cooperative_floating', 15)
    rates = RATES
    model, data = geometry.model, geometry.model.createData()
    inertia = pin.crba(model, data, nav.q)
    inertia = np.triu(inertia) + np.triu(inertia, 1).T
    base = -np.linalg.solve(inertia[:6, :6], inertia[:6, 6:] @ rates)
    assert np.linalg.norm(base) > 1e-3                    # the base does react
    h = 1e-6
    q = pin.integrate(model, nav.q, h * np.concatenate((base, rates)))
    geometry.forget()
    later = geometry.at(NavState(nav.t + h, q, nav.v, nav.goal, nav.goal_twist))
    on_target = [k for k, (_, other) in enumerate(geometry.scene.pairs)
                 if other in ('body', 'array')]
    np.testing.assert_allclose(
        ((later.distances.distance - state.distances.distance) / h)[on_target],
        (state.gradient @ rates)[on_target], atol=2e-4)
    np.testing.assert_allclose((later.ee - state.ee) / h, state.ee_jacobian @ rates, atol=2e-4)


def test_the_filter_passes_a_safe_command_unchanged():
    scenario = paper_case('cooperative_flying')
    sim = CaptureSim(scenario)
    safety = SafetyFilter(CaptureGeometry(scenario))
    command = np.array([0.1, -0.2, 0.05])
    np.testing.assert_allclose(safety(sim.nav_state(), command), command, atol=1e-7)
    assert safety.stats.changed == 0 and safety.stats.steps == 1


def test_the_filtered_command_keeps_every_barrier():
    sim = CaptureSim(IN_THE_WAY)
    for _ in range(18):                       # close to the body, still clear
        sim.step(swing_down(sim.nav_state()))
    geometry = CaptureGeometry(IN_THE_WAY)
    config = SafetyFilterConfig()
    safety = SafetyFilter(geometry, config)
    nav = sim.nav_state()
    command = np.array([0.0, -0.5, 0.0])
    rates = safety(nav, command)
    state = geometry.at(nav)
    distance = state.distances.distance
    assert distance.min() < config.activation
    active = distance < config.activation
    lower = -config.gamma * (distance - config.margin) - state.drift
    mean = 0.5 * (rates + np.zeros(3))        # the ramp from the filter's first (rest) state
    assert np.all((state.gradient @ mean)[active] >= lower[active] - 1e-7)
    assert np.all((state.gradient @ rates)[active] >= lower[active] - 1e-7)   # safe to hold
    assert np.all(np.abs(rates) <= config.rate_limit + 1e-9)
    assert safety.stats.changed == 1 and safety.stats.infeasible == 0


def test_the_filter_keeps_a_colliding_law_clear():
    blind = run_capture(IN_THE_WAY, swing_down)
    assert blind.collided
    safety = SafetyFilter(CaptureGeometry(IN_THE_WAY))
    filtered = run_capture(IN_THE_WAY, FilteredGuidance(swing_down, safety))
    assert not filtered.collided
    assert filtered.min_distance > 0.0
    assert safety.stats.changed > 0 and safety.stats.max_change > 0.1


def test_the_resolved_rate_law_captures_the_cooperative_case():
    scenario = paper_case('cooperative_flying')
    result = run_capture(scenario, ResolvedRateGuidance(scenario))
    assert result.captured and not result.collided
    assert result.capture_time < 10.0


@pytest.mark.parametrize(('field', 'value'), [('margin', -0.01), ('gamma', 0.0),
                                              ('activation', 0.01)])
def test_bad_filter_settings_are_errors(field, value):
    with pytest.raises(ValueError, match=f'safety_filter.{field}'):
        SafetyFilterConfig(**{field: value})


def test_a_bad_law_setting_is_an_error():
    with pytest.raises(ValueError, match='influence'):
        ResolvedRateConfig(influence=0.0)
