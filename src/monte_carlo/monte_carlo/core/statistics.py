"""Campaign statistics: success rates with their Wilson score intervals, binned by a parameter.

The Wilson interval (scipy's ``binomtest(...).proportion_ci(method='wilson')``) keeps its
coverage near 95 % for the small run counts and the near-100 % rates campaigns see, where the
normal approximation gives intervals past 100 %.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.stats import binomtest


@dataclass(frozen=True)
class Rate:
    """``successes`` of ``n`` runs, with the Wilson interval ``[low, high]`` at ``confidence``."""

    successes: int
    n: int
    low: float
    high: float
    confidence: float = 0.95

    @property
    def value(self) -> float:
        return self.successes / self.n if self.n else float('nan')

    def __str__(self) -> str:
        if not self.n:
            return 'success 0/0 (no runs)'
        return (f'success {self.successes}/{self.n} = {100 * self.value:.1f} % '
                f'({100 * self.confidence:.0f} % Wilson interval '
                f'{100 * self.low:.1f}–{100 * self.high:.1f} %)')


def success_rate(successes: int, n: int, confidence: float = 0.95) -> Rate:
    """The rate and its Wilson score interval (NaN bounds for ``n == 0``)."""
    if n == 0:
        return Rate(0, 0, float('nan'), float('nan'), confidence)
    ci = binomtest(successes, n).proportion_ci(confidence_level=confidence, method='wilson')
    return Rate(successes, n, float(ci.low), float(ci.high), confidence)


@dataclass(frozen=True)
class Bin:
    """Runs whose parameter lies in ``[low, high)`` (the last bin includes ``high``)."""

    low: float
    high: float
    rate: Rate


def success_by_bin(values: ArrayLike, success: ArrayLike, bins: int = 8) -> list[Bin]:
    """Success rate in ``bins`` equal-width bins of ``values`` (empty bins left out)."""
    values = np.asarray(values, dtype=float)
    success = np.asarray(success, dtype=bool)
    keep = np.isfinite(values)
    values, success = values[keep], success[keep]
    if values.size == 0:
        return []
    edges = np.linspace(values.min(), values.max(), bins + 1)
    if edges[0] == edges[-1]:
        edges = np.array([edges[0], edges[0]])
    index = np.clip(np.searchsorted(edges, values, side='right') - 1, 0, len(edges) - 2)
    result = []
    for i in range(len(edges) - 1):
        inside = index == i
        if inside.any():
            result.append(Bin(float(edges[i]), float(edges[i + 1]),
                              success_rate(int(success[inside].sum()), int(inside.sum()))))
    return result
