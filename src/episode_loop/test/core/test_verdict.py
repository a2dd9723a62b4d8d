"""The papers' success verdict: 30 s continuously inside, first entry, longest stay."""

import numpy as np
import pytest
from episode_loop.core.verdict import evaluate

DT = 0.1


def flags(*runs):
    """Concatenate (value, seconds) runs into sampled flags."""
    out = np.concatenate([np.full(int(round(seconds / DT)), value) for value, seconds in runs])
    return (np.arange(out.size) + 1) * DT, out


def test_thirty_seconds_inside_continuously_is_a_success():
    t, inside = flags((False, 100.0), (True, 30.0), (False, 10.0))
    verdict = evaluate(t, inside, DT, 30.0)
    assert verdict.success and verdict.cause == ''
    assert verdict.first_entry == pytest.approx(100.1)
    assert verdict.longest_inside == pytest.approx(30.0)


def test_interrupted_stays_do_not_add_up():
    t, inside = flags((True, 20.0), (False, 0.1), (True, 29.9), (False, 5.0))
    verdict = evaluate(t, inside, DT, 30.0)
    assert not verdict.success and verdict.cause == 'not_held'
    assert verdict.longest_inside == pytest.approx(29.9)
    assert verdict.first_entry == pytest.approx(0.1)


def test_never_inside_and_singular_stops_are_named():
    t, inside = flags((False, 50.0))
    assert evaluate(t, inside, DT, 30.0).cause == 'never_inside'
    assert np.isnan(evaluate(t, inside, DT, 30.0).first_entry)
    assert evaluate(t, inside, DT, 30.0, singular=True).cause == 'singular'
    t, inside = flags((False, 10.0), (True, 40.0))
    assert evaluate(t, inside, DT, 30.0, singular=True).success   # held before the stop
