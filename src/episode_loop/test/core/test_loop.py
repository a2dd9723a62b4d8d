"""The episode loop holds no arm size of its own: paper 003's 3-DOF arm runs on it unchanged."""

from dataclasses import replace

import numpy as np
from ctc_controller.core.ctc import CtcConfig
from episode_loop.core.loop import EpisodeSim
from episode_loop.tasks.motion_sync import MotionSyncScenario, episode_setup
from space_manipulator_dynamics.core.config import ServicerConfig
from space_manipulator_dynamics.core.model import ServicerModel

ARM_3DOF = ServicerConfig(urdf='servicer_3dof')
VERTICAL = (0.0, np.pi / 2, 0.0)       # paper 003's start (Table 5)


def three_dof_setup():
    """Motion synchronisation's sections with paper 003's servicer and arm in every block."""
    setup = episode_setup(MotionSyncScenario(omega_trg_deg=0.0, duration=3.0))
    q0 = ServicerModel(ARM_3DOF).configuration(joints=VERTICAL)
    plant = replace(setup.plant, config=replace(setup.plant.config, servicer=ARM_3DOF),
                    q0=tuple(q0.tolist()), v0=(0.0,) * (q0.size - 1))
    controller = replace(setup.controller, config=CtcConfig(model=ARM_3DOF), arm_q0=VERTICAL,
                         base_omega_world=(0.0, 0.0, 0.0))
    guidance = replace(setup.guidance, model=ARM_3DOF, arm_q0=VERTICAL,
                       nominal_joints=VERTICAL)
    return replace(setup, plant=plant, controller=controller, guidance=guidance,
                   monitor=replace(setup.monitor, servicer=ARM_3DOF))


def test_the_loop_runs_paper_003s_three_joint_arm():
    sim = EpisodeSim(three_dof_setup())
    assert sim.last_rates.shape == (3,)
    assert sim.nav_state().q.shape == (7 + 3,)
    rates = np.array([0.02, -0.01, 0.03])
    samples = []
    while not sim.done:
        samples += sim.step(rates)
    assert len(samples) == 30                            # 3 s of 10 Hz errors
    assert all(np.isfinite(errors).all() for _, errors in samples)
    # The controller tracked the commanded rates: each joint moved about rate x time.
    moved = sim.plant.q[7:] - np.array(VERTICAL)
    np.testing.assert_allclose(moved, rates * 3.0, atol=0.02)
