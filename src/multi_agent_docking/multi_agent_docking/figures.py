"""Figures like paper 004's: the training curve (Fig. 1), minimum inter-agent distances (Fig. 2),
trajectories (Fig. 3)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from spacegnc_util.plotting import pyplot as plt

from .core.config import PORTS_0


def _save(fig, path: Path) -> Path:
    """Lay out, write (PNG, 120 dpi; the folder made) and close ``fig``."""
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_training_curve(rows: Sequence[dict], path: Path) -> Path:
    """Mean evaluation episode reward and evaluation success against frames."""
    evals = [r for r in rows if r.get('eval_reward') not in ('', None)]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    top.plot([r['frames'] for r in rows], [r['train_reward'] for r in rows], lw=0.8,
             alpha=0.6, label='training episodes')
    top.plot([r['frames'] for r in evals], [r['eval_reward'] for r in evals], 'o-', ms=3,
             label='evaluation (deterministic, 200 episodes)')
    top.set_ylabel('mean episode reward')
    top.legend()
    bottom.plot([r['frames'] for r in evals], [100 * r['eval_success'] for r in evals], 'o-',
                ms=3, color='C2')
    bottom.set_ylabel('evaluation success (%), Table X')
    bottom.set_xlabel('frames')
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_min_distance(distances: Sequence[float], path: Path, danger: float = 0.2) -> Path:
    """Histogram of the per-episode minimum inter-agent distance (Fig. 2)."""
    d = np.asarray(distances)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.hist(d, bins=60, color='C0')
    ax.axvline(danger, color='C3', ls='--',
               label=f'{danger} m: {100 * np.mean(d < danger):.2f} % below')
    ax.set_xlabel('minimum inter-agent distance per episode (m)')
    ax.set_ylabel('episodes')
    ax.set_title(f'{len(d)} episodes, mean {d.mean():.3f} m')
    ax.legend()
    return _save(fig, path)


def plot_trajectories(paths: np.ndarray, path: Path, title: str) -> Path:
    """Chaser paths ``(episodes, steps + 1, 3, 2)`` around the target (Fig. 3)."""
    fig, ax = plt.subplots(figsize=(6, 7))
    ax.add_patch(plt.Circle((0, 0), 0.97, color='0.8'))
    for agent in range(paths.shape[2]):
        for episode in paths:
            ax.plot(episode[:, agent, 0], episode[:, agent, 1], color=f'C{agent}', lw=0.7,
                    alpha=0.7)
        ax.plot([], [], color=f'C{agent}', label=f'chaser {agent + 1}')
    ports = np.asarray(PORTS_0)
    ax.plot(ports[:, 0], ports[:, 1], 'k+', ms=8, label='ports at t = 0')
    ax.set_aspect('equal')
    ax.set_xlim(-1.2, 1.6)
    ax.set_ylim(-3.6, 0.2)
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    ax.set_title(title)
    ax.legend(loc='upper right', fontsize=8)
    return _save(fig, path)


def plot_fuel_tradeoff(rows: Sequence[dict], path: Path, fuel_goal: float = 20.0,
                       success_goal: float = 99.5) -> Path:
    """Success against fuel over the LQR's, one labelled point per set of actors, for Table X
    links and for 0.2 m noise, with the goals as lines (so a user can pick a point).

    :param rows: ``label``, ``fuel_vs_lqr`` (%), ``success`` and ``success_noise_0.2`` (%).
    """
    fig, ax = plt.subplots(figsize=(7, 4.5))
    fuel = [r['fuel_vs_lqr'] for r in rows]
    for key, marker, what in (('success', 'o', 'Table X links'),
                              ('success_noise_0.2', 's', 'position noise 0.2 m')):
        ax.plot(fuel, [r[key] for r in rows], marker, label=what)
    for r in rows:
        ax.annotate(r['label'], (r['fuel_vs_lqr'], r['success']), fontsize=7,
                    xytext=(3, 3), textcoords='offset points')
    ax.axvline(fuel_goal, color='C3', ls='--', lw=0.8, label=f'fuel goal +{fuel_goal:.0f} %')
    ax.axhline(success_goal, color='C2', ls='--', lw=0.8, label=f'success goal {success_goal} %')
    ax.set_xlabel('fuel over the LQR, omega = 0, successful episodes (%)')
    ax.set_ylabel('success (%)')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)
