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


def test_past_the_limit_the_oldest_stamp_goes():
    join = StampJoin(('a', 'b'), limit=3)
    for ns in (30, 10, 20):
        join.put('a', ns, ns)
    join.put('b', 20, 'b')                        # a stamp already kept: nothing goes
    assert join.stamps() == [10, 20, 30]
    join.put('a', 40, 40)
    assert join.stamps() == [20, 30, 40]
    assert join.add('b', 10, 'late') is None      # 10 starts again, 20 (the oldest) goes
    assert join.stamps() == [10, 30, 40]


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
