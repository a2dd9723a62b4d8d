"""One run's figure for a GNC engineer: what the arm, the base and the guidance did.

A page of panels against time, each with the limit it must respect: joint angles and rates
against the URDF's position and velocity limits, joint torques against the controller's
saturation, the base force and torque against the thrusters' (all as applied by the plant), the
ee position and attitude errors against the success thresholds, the smallest GJM singular value
against the stop threshold, and a 3-D view of the ee path, the base's and the goal's (world
frame). States are sampled at every guidance step (0.3 s), the errors at the monitor's period.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from episode_loop.core.episode_setup import EpisodeSetup
from episode_loop.core.loop import EpisodeSim
from episode_loop.core.run import EpisodeResult, Guidance, run_episode
from numpy.typing import NDArray
from spacegnc_util.plotting import pyplot as plt

from .figures import _save

Array = NDArray[np.float64]


@dataclass(frozen=True)
class RunDetail:
    """States at each guidance step: (k,) ``t`` s; (k, n) arm ``q`` rad, ``qd`` rad/s, ``tau``
    N m; (k, 6) base ``wrench`` [N; N m] (base frame); (k, 3) ``ee``, ``base``, ``goal`` m
    (world); (k,) ``sigma`` (smallest GJM singular value)."""

    t: Array
    q: Array
    qd: Array
    tau: Array
    wrench: Array
    ee: Array
    base: Array
    goal: Array
    sigma: Array


def simulate(setup: EpisodeSetup, guidance: Guidance) -> tuple[EpisodeResult, RunDetail]:
    """The in-process episode of ``setup`` (:func:`run_episode`) and its states."""
    rows: list[tuple] = []

    def observe(sim: EpisodeSim, sigma: float) -> None:
        q, v = sim.plant.state
        layout, effort = sim.plant.servicer.layout, sim.plant.applied_effort
        rows.append((sim.t, q[layout.arm_q], v[layout.arm_v], effort[layout.arm_v],
                     effort[:6], sim.plant.servicer.ee_placement(q).translation, q[:3],
                     sim.goal().translation, sigma))

    result = run_episode(setup, guidance, observe)
    columns = [np.array([np.array(row[i], dtype=float) for row in rows]) for i in range(9)]
    return result, RunDetail(*columns)


def _limits(ax: plt.Axes, low: float, high: float, label: str) -> None:
    for value in (low, high):
        ax.axhline(value, color='tab:red', ls='--', lw=1, label=label if value == high else None)


def plot_run(result: EpisodeResult, detail: RunDetail, setup: EpisodeSetup, path: Path,
             title: str = '') -> Path:
    """Write the run's page of panels (see the module docstring) as a PNG."""
    from space_manipulator_dynamics.core.model import ServicerModel

    model = ServicerModel(setup.plant.config.servicer)
    layout, ctc, monitor = model.layout, setup.controller.config, setup.monitor
    q_low = np.rad2deg(model.model.lowerPositionLimit[layout.arm_q])
    q_high = np.rad2deg(model.model.upperPositionLimit[layout.arm_q])
    qd_limit = np.rad2deg(model.model.velocityLimit[layout.arm_v])
    torque = min(ctc.max_joint_torque, float(np.min(model.effort_limits)))
    fig = plt.figure(figsize=(12, 17))
    grid = fig.add_gridspec(5, 2, height_ratios=(1, 1, 1, 1, 1.6))
    t = detail.t
    names = [f'joint {i + 1}' for i in range(detail.q.shape[1])]

    def panel(row: int, col: int, ylabel: str) -> plt.Axes:
        ax = fig.add_subplot(grid[row, col])
        ax.set_ylabel(ylabel)
        ax.set_xlabel('time [s]')
        ax.grid(True, alpha=0.3)
        return ax

    ax = panel(0, 0, 'joint angle [deg]')
    ax.plot(t, np.rad2deg(detail.q), lw=1)
    _limits(ax, float(q_low.min()), float(q_high.max()), 'position limit')
    ax.legend(names + ['position limit'], fontsize=6, ncol=4, loc='upper right')
    ax = panel(0, 1, 'joint rate [deg/s]')
    ax.plot(t, np.rad2deg(detail.qd), lw=1)
    _limits(ax, -float(qd_limit.min()), float(qd_limit.min()), 'velocity limit')
    ax = panel(1, 0, 'joint torque [N m]')
    ax.plot(t, detail.tau, lw=1)
    _limits(ax, -torque, torque, 'saturation')
    ax.legend(fontsize=7, loc='upper right')
    ax = panel(1, 1, 'base force [N] (base frame)')
    ax.plot(t, detail.wrench[:, :3], lw=1, label=['x', 'y', 'z'])
    _limits(ax, -ctc.max_base_force, ctc.max_base_force, 'saturation')
    ax.legend(fontsize=7, loc='upper right')
    ax = panel(2, 0, 'base torque [N m] (base frame)')
    ax.plot(t, detail.wrench[:, 3:], lw=1, label=['x', 'y', 'z'])
    _limits(ax, -ctc.max_base_torque, ctc.max_base_torque, 'saturation')
    ax = panel(2, 1, 'ee position error [cm]')
    ax.semilogy(result.t, np.maximum(result.along * 100, 1e-4), lw=1, label=r'$e_{p,ax}$')
    ax.semilogy(result.t, np.maximum(result.across * 100, 1e-4), lw=1, label=r'$e_{p,tx}$')
    ax.axhline(monitor.thresholds.position * 100, color='tab:red', ls='--', lw=1,
               label='threshold')
    ax.legend(fontsize=7, loc='upper right')
    ax = panel(3, 0, r'attitude error $e_\alpha$ [deg] (post_grasp: the target)')
    ax.semilogy(result.t, np.maximum(np.rad2deg(result.attitude), 1e-4), lw=1)
    ax.axhline(monitor.thresholds.attitude_deg, color='tab:red', ls='--', lw=1,
               label='threshold')
    ax.legend(fontsize=7, loc='upper right')
    ax = panel(3, 1, r'smallest GJM singular value $\sigma_{min}$ [-]')
    ax.plot(t, detail.sigma, lw=1)
    ax.axhline(monitor.min_singular_value, color='tab:red', ls='--', lw=1, label='stop')
    ax.legend(fontsize=7, loc='upper right')
    ax = fig.add_subplot(grid[4, :], projection='3d')
    for points, label in ((detail.ee, 'ee'), (detail.base, 'base'), (detail.goal, 'goal')):
        ax.plot(*points.T, lw=1.2, label=f'{label} path')
        ax.scatter(*points[0], s=12)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_zlabel('z [m]')
    ax.legend(fontsize=8, loc='upper left')
    ax.set_title('world frame (dots: the start)')
    verdict = result.verdict
    status = 'success' if verdict.success else f'failure ({verdict.cause})'
    fig.suptitle(f'{title}  {status}'.strip())
    return _save(fig, path)
