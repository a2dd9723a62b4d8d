"""The training figure: episode return against episodes, like paper 000's training curve."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from spacegnc_util.plotting import pyplot as plt


def plot_training_curve(progress_csv: Path, png: Path, warm_start_return: float | None = None,
                        window: int = 20) -> Path:
    """Per-episode return and its running mean over ``window`` episodes, as a PNG."""
    with Path(progress_csv).open(newline='') as stream:
        rows = list(csv.DictReader(stream))
    returns = np.array([float(r['return']) for r in rows])
    episodes = np.arange(1, len(returns) + 1)
    fig, ax = plt.subplots(figsize=(7.0, 4.0), dpi=120)
    ax.plot(episodes, returns, color='0.75', lw=0.8, label='episode return')
    if len(returns) >= window:
        mean = np.convolve(returns, np.ones(window) / window, mode='valid')
        ax.plot(episodes[window - 1:], mean, color='C0', lw=2.0,
                label=f'average over {window} episodes')
    if warm_start_return is not None:
        ax.axhline(warm_start_return, color='C1', ls='--', lw=1.2,
                   label='after the warm start (mean action)')
    steps = int(rows[-1]['timesteps']) if rows else 0
    ax.set(xlabel='PPO episode', ylabel='return (APF reward)',
           title=f'MotionSync-v0 PPO: {len(returns)} episodes, {steps} steps')
    ax.grid(alpha=0.3)
    ax.legend(loc='lower right')
    fig.tight_layout()
    png = Path(png)
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png)
    plt.close(fig)
    return png
