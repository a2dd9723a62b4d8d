"""The lockstep join by stamp: a tick comes out once all its inputs are in, whatever their order,
a duplicate replaces, and the memory is bounded."""

import pytest
from spacegnc_util.ros.stamp_join import StampJoin


def test_a_tick_comes_out_once_every_input_is_in_in_the_order_of_the_names():
    join = StampJoin(('joints', 'odom', 'goal'))
    assert join.add('goal', 0, 'g0') is None
    assert join.add('joints', 0, 'j0') is None
    assert join.add('odom', 0, 'o0') == ('j0', 'o0', 'g0')
    assert len(join) == 0                         # taken: nothing kept


def test_ticks_complete_in_any_order_and_each_keeps_its_own_values():
    join = StampJoin(('a', 'b'))
    assert join.add('a', 20, 'a20') is None       # a later tick starts first
    assert join.add('a', 10, 'a10') is None
    assert join.add('b', 20, 'b20') == ('a20', 'b20')
    assert join.stamps() == [10]
    assert join.add('b', 10, 'b10') == ('a10', 'b10')


def test_a_duplicate_replaces_and_a_tick_taken_starts_afresh():
    join = StampJoin(('a', 'b'))
    join.put('a', 0, 'first')
    assert join.add('a', 0, 'second') is None     # still one input of two
    assert join.add('b', 0, 'b') == ('second', 'b')
    assert join.add('a', 0, 'again') is None      # the same stamp after: a new tick
    assert join.stamps() == [0]


def test_take_removes_only_the_inputs_asked_for_and_only_when_all_are_in():
    join = StampJoin(('joints', 'odom', 'segment'))
    join.put('joints', 0, 'j0')
    join.put('segment', 0, 's0')
    assert join.take(0, ('joints', 'odom')) is None
    assert join.stamps() == [0]                   # nothing removed while incomplete
    join.put('odom', 0, 'o0')
    assert join.take(0, ('odom', 'joints')) == ('o0', 'j0')
    assert join.take(0, ('segment',)) == ('s0',)  # what was not asked for stays
    assert len(join) == 0
    assert join.take(5) is None                   # a stamp never seen


def test_drop_before_forgets_the_older_ticks_only():
    join = StampJoin(('a', 'b'))
    for ns in (0, 10, 20, 30):
        join.put('a', ns, ns)
    join.drop_before(20)
    assert join.stamps() == [20, 30]
    assert join.add('b', 20, 'b') == (20, 'b')


def test_past_the_limit_a_stale_stamp_goes_first_the_oldest():
    join = StampJoin(('a', 'b'), limit=3)
    for ns in (10, 20, 30):
        join.put('a', ns, ns)
        join.put('b', ns, ns)
    assert join.take(20) == (20, 20)                # 10 is now stale: never served
    assert join.put('a', 40, 40) == 0               # under the limit: nothing goes
    assert join.stamps() == [10, 30, 40]
    assert join.put('a', 50, 50) == 2               # full: the stale 10 goes (both values)
    assert join.stamps() == [30, 40, 50] and join.dropped == 2


def test_past_the_limit_the_farthest_stamp_goes_never_the_next_tick():
    """A flood of future stamps cannot push out the tick the node is about to serve."""
    join = StampJoin(('state', 'segment'), limit=3)
    join.put('state', 0, 's0')
    for k in range(1, 1000):                        # the flood: 999 future segments
        join.put('segment', 1000 + k, 'junk')
    assert join.stamps() == [0, 1001, 1002] and join.dropped == 997
    assert join.put('segment', 0, 'real') == 0      # a stamp kept: nothing goes
    assert join.put('state', 10, 's10') == 1        # nearer than the junk: 1002 goes
    assert join.stamps() == [0, 10, 1001]
    assert join.take(0) == ('s0', 'real')
    join.put('state', 20, 's20')
    assert join.put('segment', 5000, 'junk') == 1   # full, farther than all: refused
    assert join.stamps() == [10, 20, 1001]


def test_inputs_may_be_any_hashable_and_unknown_ones_are_refused():
    join = StampJoin(range(3))
    assert join.add(2, 0, 'c') is None
    assert join.add(0, 0, 'a') is None
    assert join.add(1, 0, 'b') == ('a', 'b', 'c')
    with pytest.raises(KeyError, match='not an input'):
        join.put(3, 0, 'd')
    with pytest.raises(ValueError, match='distinct'):
        StampJoin(('a', 'a'))
    with pytest.raises(ValueError, match='limit'):
        StampJoin(('a',), limit=0)
