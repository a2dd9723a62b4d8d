"""Wilson intervals (known answers) and success by parameter bin."""

import pytest
from monte_carlo.core.statistics import success_by_bin, success_rate


def test_the_issue_example_and_the_edges():
    rate = success_rate(38, 40)
    assert (rate.low, rate.high) == pytest.approx((0.8350, 0.9862), abs=1e-4)
    assert str(rate) == 'success 38/40 = 95.0 % (95 % Wilson interval 83.5–98.6 %)'
    # All successes: the interval still has width (unlike the normal approximation's 0).
    assert success_rate(10, 10).low == pytest.approx(0.7225, abs=1e-4)
    assert success_rate(10, 10).high == pytest.approx(1.0)
    assert success_rate(0, 5).low == pytest.approx(0.0, abs=1e-12)
    assert str(success_rate(0, 0)) == 'success 0/0 (no runs)'


def test_bins_count_every_finite_run_once():
    values = [10.0, 20.0, 30.0, 40.0, 200.0, float('nan')]
    success = [True, True, False, True, False, True]
    bins = success_by_bin(values, success, bins=4)
    assert sum(b.rate.n for b in bins) == 5
    assert bins[0].low == 10.0 and bins[-1].high == 200.0
    assert (bins[0].rate.successes, bins[0].rate.n) == (3, 4)
    assert (bins[-1].rate.successes, bins[-1].rate.n) == (0, 1)
