"""SequenceBook: B worlds' episodes laid on the one-world timeline of the paper, by hand."""

import numpy as np

from mrtanav.eval.sequences import SequenceBook


def _book_two_worlds(budget_s: float) -> SequenceBook:
    # world 0 plays sequence 0: three 10 s episodes (E_g 3), then starts sequence 3.
    # world 1 plays sequence 1: one 5 s success; then sequence 2: an 8 s episode, repeated.
    book = SequenceBook(2, budget_s)
    book.end_episode(1, 5.0, new_sequence=True, record=0)    # t = 5:  seq 1 done -> world 1 on seq 2
    book.end_episode(0, 10.0, new_sequence=False, record=1)  # t = 10
    book.end_episode(1, 8.0, new_sequence=False, record=2)   # t = 13: seq 2, position 0
    book.end_episode(0, 10.0, new_sequence=False, record=3)  # t = 20
    book.end_episode(0, 10.0, new_sequence=True, record=4)   # t = 30: seq 0 done -> world 0 on seq 3
    return book


def test_episodes_count_in_sequence_order_by_virtual_start():
    # timeline: seq 0 at 0, 10, 20; seq 1 at 30; seq 2 at 35, then its second episode (still playing)
    assert _book_two_worlds(30.0).counted() == [1, 3, 4]
    assert _book_two_worlds(32.0).counted() == [1, 3, 4, 0]
    assert _book_two_worlds(36.0).counted() == [1, 3, 4, 0, 2]
    # the timeline stops at the first episode still being played (world 1's seq 2, position 1)
    assert _book_two_worlds(1e9).counted() == [1, 3, 4, 0, 2]


def test_start_lower_bound_of_each_worlds_current_episode():
    book = _book_two_worlds(100.0)
    # world 0: seq 3, after seq 0 (30 s), seq 1 (5 s) and seq 2 (8 s done + world 1's 2 s so far)
    # world 1: seq 2 position 1, after seq 0 and seq 1 (35 s) and its own 8 s
    bound = book.starts_lower_bound(np.array([4.0, 2.0]))
    np.testing.assert_allclose(bound, [30.0 + 5.0 + 8.0 + 2.0, 35.0 + 8.0])
    # it only grows as the worlds play on
    assert (book.starts_lower_bound(np.array([6.0, 3.0])) >= bound).all()


def test_no_episode_is_counted_before_one_is_booked():
    assert SequenceBook(4, 10.0).counted() == []
