"""Class 1 of issue 12: a checkpoint never gives a wrong result.

Each chunk carries its index, its design range and the digest of the sweep's parameters;
resume checks the manifest and every chunk; the assembled result is checked to cover every
design once; a damaged checkpoint is one line naming the file and the fix.
"""

from __future__ import annotations

import json
import os
import shutil
from concurrent.futures import Future

import numpy as np
import pytest

from ftdesign.sweep import SweepSpec, run_sweep

from ._helpers import assert_one_line_error, run

SMALL = ["sweep", "--step", "0.1", "--points", "40", "--manifold-samples", "16",
         "--backend", "numpy", "--workers", "1", "--chunk-size", "8"]  # 66 designs, 9 chunks


@pytest.fixture
def swept(tmp_path, capsys):
    """A completed checkpoint folder and the JSON document of the same sweep."""
    ck = tmp_path / "ck"
    code, out, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert code == 0, err
    return ck, json.loads(out)


def test_swapped_chunk_is_refused_and_restart_recovers(swept, capsys):
    ck, doc = swept
    shutil.copyfile(ck / "chunk-00006.npz", ck / "chunk-00005.npz")
    code, _, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert_one_line_error(code, err, "chunk-00005.npz", "--restart")
    code, out, err = run(capsys, SMALL + ["--checkpoint", ck, "--restart", "--json"])
    assert code == 0, err
    again = json.loads(out)
    assert again["designs"] == doc["designs"] and len(again["designs"]) == 66


def test_deleted_manifest_and_other_parameters_are_refused(swept, capsys):
    ck, _ = swept
    (ck / "manifest.json").unlink()
    other = [("39" if a == "40" else a) for a in SMALL]
    code, _, err = run(capsys, other + ["--checkpoint", ck, "--json"])
    assert_one_line_error(code, err, "chunk-00000.npz", "--restart")


def test_deleted_manifest_same_parameters_resumes(swept, capsys):
    ck, doc = swept
    (ck / "manifest.json").unlink()
    code, out, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert code == 0, err
    assert json.loads(out)["designs"] == doc["designs"]


@pytest.mark.parametrize("damage", ["truncated", "empty", "garbage", "old-format"])
def test_damaged_chunk_is_one_line_naming_the_file(swept, capsys, damage):
    ck, _ = swept
    path = ck / "chunk-00002.npz"
    if damage == "truncated":
        path.write_bytes(path.read_bytes()[:100])
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "garbage":
        path.write_bytes(b"PK\x03\x04" + os.urandom(300))
    else:  # a chunk without the fields that say what it covers
        with np.load(path) as data:
            arrays = {k: data[k] for k in data.files if not k.startswith("meta_")}
        with open(path, "wb") as fh:
            np.savez(fh, **{k: v for k, v in arrays.items() if k in (
                "link_lengths", "same_objective", "same_components", "same_configurations",
                "same_locations", "any_objective", "any_components", "any_configurations",
                "any_locations")})
    code, _, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert_one_line_error(code, err, "chunk-00002.npz", "--restart")


@pytest.mark.parametrize("text", ["[1, 2]", "{", "", '{"format": "x"}', "null", '"s"'])
def test_damaged_manifest_is_one_line_naming_the_file(swept, capsys, text):
    ck, _ = swept
    (ck / "manifest.json").write_text(text)
    code, _, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert_one_line_error(code, err, "manifest.json", "--restart")


def test_chunk_out_of_range_is_refused(swept, capsys):
    ck, _ = swept
    shutil.copyfile(ck / "chunk-00001.npz", ck / "chunk-00042.npz")
    code, _, err = run(capsys, SMALL + ["--checkpoint", ck, "--json"])
    assert_one_line_error(code, err, "chunk-00042.npz", "--restart")


def test_chunk_says_what_it_covers(swept):
    ck, _ = swept
    with np.load(ck / "chunk-00003.npz") as data:
        assert int(data["meta_chunk_index"]) == 3
        np.testing.assert_array_equal(data["meta_design_indices"], np.arange(24, 32))
        digest = str(data["meta_digest"])
    manifest = json.loads((ck / "manifest.json").read_text())
    assert manifest["digest"] == digest and len(digest) == 64


class _WrongRangeExecutor:
    """An executor whose chunk 1 answers for the designs of chunk 2 (a broken worker)."""

    def submit(self, fn, spec, start, stop):
        fut: Future = Future()
        if start == 8:
            start, stop = 16, 24
        fut.set_result(fn(spec, start, stop))
        return fut


def test_result_must_cover_every_design_exactly_once():
    spec = SweepSpec(step=0.1, points=30, manifold_samples=12, chunk_size=8, backend="numpy")
    with pytest.raises(ValueError, match="design"):
        run_sweep(spec, executor=_WrongRangeExecutor())


def test_library_resume_refuses_a_renamed_chunk(tmp_path):
    spec = SweepSpec(step=0.1, points=30, manifold_samples=12, chunk_size=8, backend="numpy")
    run_sweep(spec, checkpoint=tmp_path / "ck")
    os.replace(tmp_path / "ck" / "chunk-00004.npz", tmp_path / "ck" / "chunk-00003.npz")
    with pytest.raises(ValueError, match="chunk-00003.npz"):
        run_sweep(spec, checkpoint=tmp_path / "ck")


def test_chunk_is_fsynced_before_the_rename(tmp_path, monkeypatch):
    calls: list[str] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd):
        calls.append(f"fsync:{os.readlink(f'/proc/self/fd/{fd}')}")
        return real_fsync(fd)

    def replace(src, dst, **kw):
        calls.append(f"replace:{src}")
        return real_replace(src, dst, **kw)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    spec = SweepSpec(step=0.5, points=20, manifold_samples=8, chunk_size=8, backend="numpy")
    run_sweep(spec, checkpoint=tmp_path / "ck")
    replaced = [c.split(":", 1)[1] for c in calls if c.startswith("replace:")]
    assert replaced, calls
    for tmp in replaced:  # the manifest and the chunk: each written, flushed, then renamed
        assert f"fsync:{tmp}" in calls, (tmp, calls)
        assert calls.index(f"fsync:{tmp}") < calls.index(f"replace:{tmp}")
    assert (tmp_path / "ck" / "chunk-00000.npz").stat().st_size > 0
