"""Issue 25 item 12: a malformed .npy file, whatever its bytes, is one line naming it; it is
never called a pickle and the message never suggests ``allow_pickle``.

The header is parsed before any data is read; hypothesis feeds the reader arbitrary bytes,
and bytes behind a valid magic string, so that every branch of the header parser is hit.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftdesign.interop.matrix import load_matrix

from ._helpers import assert_one_line_error, run

MAGIC = np.lib.format.magic(1, 0)


def _header(text: bytes) -> bytes:
    """A version 1.0 header holding ``text``, padded as numpy pads it."""
    body = text + b" " * ((-(len(MAGIC) + 2 + len(text) + 1)) % 64) + b"\n"
    return MAGIC + len(body).to_bytes(2, "little") + body


def _refused_cleanly(tmp_path, data: bytes) -> None:
    p = tmp_path / "f.npy"
    p.write_bytes(data)
    try:
        arr = load_matrix(p)
    except ValueError as exc:
        text = str(exc)
        assert "\n" not in text and str(p) in text
        assert "pickle" not in text.lower()
        return
    assert arr.ndim == 2 and np.all(np.isfinite(arr))


@settings(max_examples=150)
@given(st.binary(max_size=300))
def test_any_bytes(tmp_path_factory, data):
    _refused_cleanly(tmp_path_factory.mktemp("npy"), data)


@settings(max_examples=150)
@given(st.binary(max_size=200))
def test_any_bytes_behind_the_magic(tmp_path_factory, data):
    _refused_cleanly(tmp_path_factory.mktemp("npy"), MAGIC + data)


@settings(max_examples=150)
@given(descr=st.sampled_from(["'<f8'", "'|O'", "'<c16'", "'<i4'", "'>f4'", "'S3'", "[('a', '<f8')]",
                              "'<f8", "1", "None"]),
       fortran=st.sampled_from(["False", "True", "0", "'x'"]),
       shape=st.sampled_from(["(2, 3)", "(3,)", "()", "(-1, 3)", "(10**12, 3)", "(2, 3",
                              "(2.5, 3)", "[2, 3]", "(1000000000000000000000, 1)"]),
       data=st.binary(max_size=64))
def test_generated_headers(tmp_path_factory, descr, fortran, shape, data):
    header = f"{{'descr': {descr}, 'fortran_order': {fortran}, 'shape': {shape}, }}".encode()
    _refused_cleanly(tmp_path_factory.mktemp("npy"), _header(header) + data)


def test_a_valid_file_still_loads(tmp_path):
    np.save(tmp_path / "q.npy", np.arange(6.0).reshape(2, 3))
    np.testing.assert_array_equal(load_matrix(tmp_path / "q.npy"), [[0, 1, 2], [3, 4, 5]])


def test_object_arrays_are_not_unpickled(tmp_path):
    np.save(tmp_path / "o.npy", np.array([[{"a": 1}]], dtype=object), allow_pickle=True)
    with pytest.raises(ValueError, match="holds Python objects") as info:
        load_matrix(tmp_path / "o.npy")
    assert "pickle" not in str(info.value)


def test_truncated_data(tmp_path):
    data = _header(b"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 4), }") + b"\0" * 40
    (tmp_path / "t.npy").write_bytes(data)
    with pytest.raises(ValueError, match="its header describes 16 values"):
        load_matrix(tmp_path / "t.npy")


@pytest.mark.parametrize("argv", [
    ["analyze", "--jacobian", "{f}"],
    ["analyze", "--dh", "{dh}", "--task", "planar", "--configurations", "{f}"],
    ["workspace", "--links", "1", "1", "1", "--tasks", "{f}", "--resolution", "8"],
])
def test_every_command_says_bad_header(tmp_path, capsys, argv):
    f = tmp_path / "f.npy"
    f.write_bytes(b"not numpy")
    dh = tmp_path / "t.csv"
    dh.write_text("a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n")
    code, _, err = run(capsys, [a.format(f=f, dh=dh) for a in argv])
    line = assert_one_line_error(code, err, "f.npy: not a .npy file (bad header)")
    assert "pickle" not in line
