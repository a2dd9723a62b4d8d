"""The in-process episode: the classical baseline closing the loop on the physics core."""

from dataclasses import replace

import numpy as np
from drl_guidance.core.classical import DlsGuidance
from episode_loop.core.run import run_episode
from episode_loop.tasks.motion_sync import Q_M0_DEG, episode_setup, sample_scenario


def baseline() -> DlsGuidance:
    return DlsGuidance(nominal_joints=np.deg2rad(Q_M0_DEG))


def test_baseline_synchronises_with_a_target_spinning_at_1_deg_s():
    scenario = replace(sample_scenario(np.random.default_rng(0)), omega_trg_deg=1.0, duration=90.0)
    result = run_episode(episode_setup(scenario), baseline())
    assert result.verdict.success, result.verdict
    assert 5.0 < result.verdict.first_entry < 60.0
    assert result.across[0] > 0.3                       # it started far outside
    again = run_episode(episode_setup(scenario), baseline())
    np.testing.assert_array_equal(again.across, result.across)     # same inputs, same episode
