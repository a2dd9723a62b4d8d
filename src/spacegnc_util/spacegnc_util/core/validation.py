"""Validation helpers shared by every spacegnc core config: one clear error naming the field."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


def require(condition: bool, field: str, message: str) -> None:
    """Raise ``ValueError('<field>: <message>')`` unless ``condition`` holds."""
    if not condition:
        raise ValueError(f'{field}: {message}')


def require_positive(field: str, value: float) -> None:
    """Finite and strictly positive."""
    require(bool(np.isfinite(value)) and value > 0.0, field,
            f'must be a positive number, got {value!r}')


def require_non_negative(field: str, value: float) -> None:
    """Finite and >= 0."""
    require(bool(np.isfinite(value)) and value >= 0.0, field, f'must be >= 0, got {value!r}')


def require_choice(field: str, value: str, choices: Sequence[str]) -> None:
    """One of ``choices``."""
    require(value in choices, field, f'must be one of {", ".join(choices)}, got {value!r}')


def all_finite(array: NDArray[np.float64]) -> bool:
    """True when no entry is NaN or Inf, for 1-D float arrays in hot loops.

    The sum is NaN or Inf as soon as one entry is (or it overflows, |x| ~ 1e308, which is as
    bad); on short vectors summing the Python floats is ~3x cheaper than
    ``np.isfinite(x).all()`` and ~2x cheaper than ``x @ x``.
    """
    return math.isfinite(sum(array.tolist()))


def finite_vector(field: str, value: ArrayLike, size: int | None = None) -> NDArray[np.float64]:
    """Return ``value`` as a 1-D float array, checking its length and that it is all finite.

    Every state, command and parameter entering a core passes through here, so a NaN or a
    wrong-sized array is stopped at the door instead of propagating into the state.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f'{field}: not a numeric vector ({exc})') from None
    if array.ndim != 1:               # the reshape costs as much as the rest when not needed
        array = array.reshape(-1)
    if size is not None and array.size != size:
        raise ValueError(f'{field}: expected {size} values, got {array.size}')
    if not all_finite(array):     # hot path: no message built unless it fails
        raise ValueError(f'{field}: contains NaN or Inf: {array.tolist()}')
    return array
