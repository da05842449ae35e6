"""The one insertion sort of the compiled kernels (:mod:`ftdesign._compiled._sort`).

It sorts the leading ``n`` keys in place, moves a companion array along (stably: equal
keys keep their order) and sorts one array when the companion is the keys themselves.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")

from ftdesign._compiled._sort import sort_by_key  # noqa: E402

keys_lists = st.lists(st.sampled_from([-1.5, 0.0, 0.25, 2.0, np.inf, -np.inf]) | st.floats(
    -1e3, 1e3, allow_nan=False), max_size=12)


@given(keys_lists, st.data())
def test_sorts_the_prefix_and_moves_the_companion_stably(keys, data):
    n = data.draw(st.integers(0, len(keys)))
    a = np.array(keys, dtype=float)
    w = np.arange(a.size, dtype=float)
    sort_by_key(a, w, n)
    order = np.argsort(np.array(keys[:n], dtype=float), kind="stable")
    np.testing.assert_array_equal(a[:n], np.array(keys, dtype=float)[:n][order])
    np.testing.assert_array_equal(w[:n], order.astype(float))
    np.testing.assert_array_equal(a[n:], np.array(keys[n:], dtype=float))  # untouched
    np.testing.assert_array_equal(w[n:], np.arange(n, len(keys), dtype=float))


@given(keys_lists)
def test_one_array_sorts_itself(keys):
    a = np.array(keys, dtype=float)
    sort_by_key(a, a, a.size)
    np.testing.assert_array_equal(a, np.sort(np.array(keys, dtype=float)))
