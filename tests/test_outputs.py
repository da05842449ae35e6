"""Reading Jacobian files and writing results atomically."""

from __future__ import annotations

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ftdesign.interop.matrix import load_jacobian
from ftdesign.outputs import atomic_path, to_jsonable, write_json_atomic

J = [[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]


def test_load_all_formats(tmp_path):
    (tmp_path / "a.json").write_text(json.dumps(J))
    (tmp_path / "b.json").write_text(json.dumps({"jacobian": J, "note": "x"}))
    (tmp_path / "c.csv").write_text("# a comment\n1,0,1\n0, 1, 1\n")
    np.save(tmp_path / "d.npy", np.array(J))
    for name in ("a.json", "b.json", "c.csv", "d.npy"):
        assert_allclose(load_jacobian(tmp_path / name), J)


@pytest.mark.parametrize(
    "name, content, exc, match",
    [
        ("x.json", "{not json", ValueError, r"not valid JSON"),
        ("x.json", '{"foo": [[1, 2]]}', ValueError, r"object with key 'jacobian', got an object with keys: foo"),
        ("x.json", "[[1, 2], [3]]", ValueError, r"expected a rectangular numeric matrix"),
        ("x.json", "[1, 2, 3]", ValueError, r"expected a non-empty 2-D matrix, got shape \(3,\)"),
        ("x.csv", "1,a,3\n", ValueError, r"line 1 is not a row of numbers"),
        ("x.txt", "1 2 3", ValueError, r"unknown file type '.txt'"),
        ("x.json", "[[1, NaN, 2]]", ValueError, r"must be finite"),
    ],
)
def test_load_rejects_bad_files(tmp_path, name, content, exc, match):
    p = tmp_path / name
    p.write_text(content)
    with pytest.raises(exc, match=match):
        load_jacobian(p)


def test_load_missing_and_pickled(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        load_jacobian(tmp_path / "missing.json")
    np.save(tmp_path / "obj.npy", np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(ValueError, match="holds Python objects"):
        load_jacobian(tmp_path / "obj.npy")
    with pytest.raises(ValueError, match="not a regular file"):
        load_jacobian(tmp_path)


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.json"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("killed")
    assert not target.exists()
    assert list(tmp_path.iterdir()) == []
    write_json_atomic(target, {"x": np.arange(3), "y": np.float64(np.nan)})
    assert json.loads(target.read_text()) == {"x": [0, 1, 2], "y": None}


def test_to_jsonable_types():
    assert to_jsonable({"a": (np.int64(1), np.bool_(True))}) == {"a": [1, True]}


def test_atomic_write_honours_umask(tmp_path):
    import os
    import stat

    old = os.umask(0o022)
    try:
        write_json_atomic(tmp_path / "a.json", {})
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o644
