"""The shared validation helpers: what they accept, what they stop, and the field they name."""

import numpy as np
import pytest
from spacegnc_util.core.validation import all_finite, finite_vector


@pytest.mark.parametrize('bad', [np.nan, np.inf, -np.inf])
def test_all_finite_sees_any_nan_or_inf(bad):
    x = np.linspace(-1.0, 1.0, 13)
    assert all_finite(x)
    for i in (0, 6, 12):
        y = x.copy()
        y[i] = bad
        assert not all_finite(y)


def test_all_finite_sees_opposite_infinities_and_overflow():
    assert not all_finite(np.array([np.inf, -np.inf]))
    assert not all_finite(np.array([1e308, 1e308]))     # as bad as an Inf
    assert all_finite(np.array([1e200, -1e200, 0.0]))
    assert all_finite(np.zeros(0))


def test_finite_vector_flattens_checks_the_size_and_names_the_field():
    np.testing.assert_array_equal(finite_vector('x', [[1, 2], [3, 4]]), [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(finite_vector('x', 3.0, 1), [3.0])
    x = np.arange(3.0)
    assert finite_vector('x', x, 3) is x               # no copy on the hot path
    with pytest.raises(ValueError, match='^x: expected 4 values, got 3$'):
        finite_vector('x', x, 4)
    with pytest.raises(ValueError, match='^x: contains NaN or Inf'):
        finite_vector('x', [1.0, np.nan])
    with pytest.raises(ValueError, match='^x: not a numeric vector'):
        finite_vector('x', 'abc')
