"""Figures in the style of the papers': errors against time with thresholds, and a campaign's
histograms, success against a parameter and error envelopes (paper 001 Figs. 5 and 9), and
success by grasp quadrant (paper 002 Figs. 4-7)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from episode_loop.core.run import EpisodeResult
from episode_loop.tasks.capture_episode import CaptureResult
from scipy.stats import gaussian_kde
from spacegnc_util.plotting import pyplot as plt

from .core.statistics import Bin, Rate


def plot_ee_errors(result: EpisodeResult, path: Path, threshold_m: float,
                   threshold_deg: float, title: str = '') -> Path:
    """Write a PNG of the along / across / attitude errors against time, with thresholds."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    series = ((result.along * 100, threshold_m * 100, r'$e_{p,ax}$ [cm]'),
              (result.across * 100, threshold_m * 100, r'$e_{p,tx}$ [cm]'),
              (np.rad2deg(result.attitude), threshold_deg, r'$e_\alpha$ [deg]'))
    for ax, (values, limit, label) in zip(axes, series, strict=True):
        ax.semilogy(result.t, np.maximum(values, 1e-4), lw=1.2)
        ax.axhline(limit, color='tab:red', ls='--', lw=1, label='threshold')
        ax.set_ylabel(label)
        ax.grid(True, which='both', alpha=0.3)
    verdict = result.verdict
    if np.isfinite(verdict.first_entry):
        for ax in axes:
            ax.axvline(verdict.first_entry, color='tab:green', lw=1, label='first entry')
    axes[0].legend(loc='upper right')
    axes[-1].set_xlabel('time [s]')
    status = 'success' if verdict.success else f'failure ({verdict.cause})'
    fig.suptitle(f'{title}  {status}'.strip())
    return _save(fig, path)


def plot_capture(result: CaptureResult, path: Path, capture_radius: float,
                 title: str = '') -> Path:
    """Write a PNG of a capture episode (paper 003): the ee's distance to the grasp point and
    the smallest clearance of any monitored pair against time, with the capture radius and
    contact (0) marked."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    series = ((result.ee_distance, capture_radius, 'tab:green', 'capture radius',
               'ee to grasp point [cm]'),
              (result.clearance, 0.0, 'tab:red', 'contact', 'smallest clearance [cm]'))
    for ax, (values, line, color, label, ylabel) in zip(axes, series, strict=True):
        ax.plot(result.t, values * 100, lw=1.2)
        ax.axhline(line * 100, color=color, ls='--', lw=1, label=label)
        if result.captured:
            ax.axvline(result.capture_time, color='tab:green', lw=1)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc='upper right')
    axes[-1].set_xlabel('time [s]')
    status = ('captured' if result.captured else 'not captured') + (
        ', contact' if result.collided else ', no contact')
    fig.suptitle(f'{title}  {status}'.strip())
    return _save(fig, path)


def plot_grasp_quadrants(panels: dict[str, tuple[np.ndarray, np.ndarray, list[Rate]]],
                         path: Path, title: str = '') -> Path:
    """Paper 002's Figs. 4-7: one panel per guidance of the grasp points on the target face
    (``points`` (n, 2), target-frame y and z), a dot where the run succeeded and a cross where
    it failed, and each quadrant's success (``rates``, quadrants 1 to 4)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.4), squeeze=False)
    reach = max(float(np.abs(points).max(initial=0.0)) for points, _, _ in panels.values())
    edge = 1.15 * max(reach, 1e-3)
    corners = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    for ax, (label, (points, success, rates)) in zip(axes[0], panels.items(), strict=True):
        ax.scatter(*points[success].T, s=14, color='tab:green', label='success')
        ax.scatter(*points[~success].T, s=18, marker='x', color='tab:red', label='failure')
        ax.axhline(0.0, color='gray', lw=0.8)
        ax.axvline(0.0, color='gray', lw=0.8)
        for q, ((sy, sz), rate) in enumerate(zip(corners, rates, strict=True), start=1):
            text = f'Q{q}: {rate.successes}/{rate.n}' if rate.n else f'Q{q}: –'
            ax.text(sy * 0.95 * edge, sz * 0.95 * edge, text, fontsize=8,
                    ha='right' if sy > 0 else 'left', va='top' if sz > 0 else 'bottom')
        ax.set_xlim(-edge, edge)
        ax.set_ylim(-edge, edge)
        ax.set_aspect('equal')
        ax.set_xlabel('grasp point y [m] (target frame)')
        ax.set_ylabel('grasp point z [m]')
        ax.set_title(label)
    axes[0][0].legend(loc='lower left', bbox_to_anchor=(0.0, 1.08), ncol=2, fontsize=8)
    fig.suptitle(title)
    return _save(fig, path)


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


#: Fewer runs than this get no kernel density: on a handful of points it draws a shape the
#: data do not have.
MIN_KDE_RUNS = 20


def plot_histograms(samples: dict[str, np.ndarray], path: Path, title: str = '') -> Path:
    """One histogram per named sample (s), each with its Gaussian kernel density fit (from
    ``MIN_KDE_RUNS`` runs), scaled to counts (paper 000's first-entry and time-inside
    distributions)."""
    fig, axes = plt.subplots(1, len(samples), figsize=(5 * len(samples), 3.8), squeeze=False)
    for ax, (label, values) in zip(axes[0], samples.items(), strict=True):
        values = values[np.isfinite(values)]
        ax.set_xlabel(label)
        ax.set_ylabel('runs')
        ax.grid(True, alpha=0.3)
        if values.size == 0:
            ax.text(0.5, 0.5, 'no run', ha='center', transform=ax.transAxes)
            continue
        counts, edges, _ = ax.hist(values, bins=min(30, max(5, values.size // 3)), alpha=0.6)
        if values.size >= MIN_KDE_RUNS and np.unique(values).size > 2:
            grid = np.linspace(edges[0], edges[-1], 200)
            density = gaussian_kde(values)(grid) * values.size * (edges[1] - edges[0])
            ax.plot(grid, density, color='tab:red', lw=1.5, label='kernel density')
            ax.legend(loc='upper right')
    fig.suptitle(title)
    return _save(fig, path)


def plot_success_vs(bins: list[Bin], path: Path, parameter: str, title: str = '') -> Path:
    """Success rate per bin of a parameter with 95 % Wilson bars (paper 001 Fig. 9);
    ``parameter`` is the x label (its name as a reader knows it, with its unit)."""
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    centres = np.array([(b.low + b.high) / 2 for b in bins])
    rates = np.array([b.rate.value for b in bins]) * 100
    below = rates - np.array([b.rate.low for b in bins]) * 100
    above = np.array([b.rate.high for b in bins]) * 100 - rates
    ax.errorbar(centres, rates, yerr=[below, above], fmt='o-', capsize=4)
    for x, b in zip(centres, bins, strict=True):
        ax.annotate(f'{b.rate.n}', (x, 2), ha='center', fontsize=8, color='gray')
    ax.set_ylim(0, 105)
    ax.set_xlabel(parameter)
    ax.set_ylabel('success [%] (95 % Wilson)')
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    return _save(fig, path)


def plot_envelopes(t: np.ndarray, series: dict[str, tuple[np.ndarray, float | None]], path: Path,
                   title: str = '') -> Path:
    """Median, 5-95 % and min-max of every run's error against time (paper 001 Fig. 5).

    :param t: (k,) common time grid, s.
    :param series: label -> ((runs, k) values, NaN after a run's end; threshold or None).
    """
    fig, axes = plt.subplots(len(series), 1, figsize=(8, 2.4 * len(series)), sharex=True,
                             squeeze=False)
    for ax, (label, (values, limit)) in zip(axes[:, 0], series.items(), strict=True):
        floor = np.maximum(values, 1e-4)
        low, p5, p50, p95, high = np.nanpercentile(floor, [0, 5, 50, 95, 100], axis=0)
        ax.fill_between(t, low, high, color='tab:blue', alpha=0.15, label='min-max')
        ax.fill_between(t, p5, p95, color='tab:blue', alpha=0.3, label='5-95 %')
        ax.semilogy(t, p50, color='tab:blue', lw=1.2, label='median')
        if limit is not None:
            ax.axhline(limit, color='tab:red', ls='--', lw=1, label='threshold')
        ax.set_ylabel(label)
        ax.grid(True, which='both', alpha=0.3)
    axes[0, 0].legend(loc='upper right', fontsize=8)
    axes[-1, 0].set_xlabel('time [s]')
    fig.suptitle(title)
    return _save(fig, path)
