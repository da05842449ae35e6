"""The fast CSV path of ``load_matrix`` (numpy's C reader) reads what the csv reader reads.

``interop.matrix._read_csv_fast`` exists for speed only (a 10^5-row configuration table);
for any file, ``load_matrix`` with it gives the same array, or the same error message, as
``load_matrix`` with the reference reader alone.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ftdesign.interop import matrix

#: Pieces of CSV text, plain and awkward: numbers Python's float and numpy may read
#: differently, blanks, quotes, comments in every position, line endings, a BOM.
TOKENS = ["1", "-2.5", "3e2", ".5", "5.", "+7", "1e400", "nan", "-inf", "Infinity", "1_0",
          "0x1", "١", "\u00a0", " ", "\t", ",", ",", ",", "\n", "\n", "\r\n", "\r", "#",
          "# c", '"', '"1"', "x", ";", "", "\x0b", "\x1c", "\ufeff"]


def _outcome(path, fast: bool, monkeypatch):
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(matrix, "_read_csv_fast", lambda p: None)
        try:
            return ("ok", matrix.load_matrix(path))
        except ValueError as exc:
            return ("error", str(exc))


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(TOKENS), max_size=30))
def test_fast_path_agrees_with_the_csv_reader(tmp_path, monkeypatch, tokens):
    path = tmp_path / "m.csv"
    path.write_bytes("".join(tokens).encode("utf-8"))
    fast, slow = _outcome(path, True, monkeypatch), _outcome(path, False, monkeypatch)
    assert fast[0] == slow[0], (tokens, fast, slow)
    if fast[0] == "ok":
        np.testing.assert_array_equal(fast[1], slow[1])
    else:
        assert fast[1] == slow[1]


@pytest.mark.parametrize("text", ["1,2,3\n4,5,6\n", "# q1,q2\n0.1,0.2\n0.3,0.4\n",
                                  "\ufeff1,2\r\n3,4\r\n", "7\n8\n9\n", "1.25e-3, -2 ,+4\n"])
def test_plain_tables_take_the_fast_path(tmp_path, text):
    path = tmp_path / "m.csv"
    path.write_text(text, encoding="utf-8")
    fast = matrix._read_csv_fast(path)
    assert fast is not None
    np.testing.assert_array_equal(fast, np.asarray(matrix._read_csv_matrix(path)))


@pytest.mark.parametrize("text", ["1,2 # note\n", "  # indented comment\n1,2\n", '"1",2\n',
                                  "1 2 3\n", "1,,2\n", "#only\n", "", "1,2\n3\n"])
def test_anything_else_is_left_to_the_csv_reader(tmp_path, text):
    path = tmp_path / "m.csv"
    path.write_text(text, encoding="utf-8")
    assert matrix._read_csv_fast(path) is None


def test_a_large_table_round_trips_exactly(tmp_path):
    q = np.random.default_rng(0).uniform(-3, 3, size=(2000, 7))
    path = tmp_path / "q.csv"
    np.savetxt(path, q, delimiter=",", fmt="%.17g")
    np.testing.assert_array_equal(matrix.load_matrix(path), q)


@pytest.mark.parametrize("data", [b"\xff\xfe1,2\n", b"1,2\n3,\xe94\n", b"1,2\r3,4\r", b"\x1c1,2#\n"])
def test_raw_bytes_agree_with_the_csv_reader(tmp_path, monkeypatch, data):
    path = tmp_path / "m.csv"
    path.write_bytes(data)
    fast, slow = _outcome(path, True, monkeypatch), _outcome(path, False, monkeypatch)
    assert fast[0] == slow[0]
    if fast[0] == "ok":
        np.testing.assert_array_equal(fast[1], slow[1])
    else:
        assert fast[1] == slow[1]
