"""ftdesign analyze on many configurations: --out columns, streamed --json, --workers, --backend."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

from ftdesign._compiled import AUTO_MIN_BATCH  # noqa: E402
from ftdesign.analysis import analyze_configurations, summarize  # noqa: E402
from ftdesign.interop import load_urdf  # noqa: E402
from ftdesign.outputs import to_jsonable  # noqa: E402


def _cli(capsys, *args):
    from ftdesign.cli.main import main

    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def _panda_args(samples):
    from tests._extras import example_urdf

    return ("analyze", "--urdf", example_urdf("panda"), "--ee", "panda_hand_tcp",
            "--samples", samples, "--threshold", 0.02)


def test_cli_columns_json_and_workers_agree(capsys, tmp_path):
    N = 2 * AUTO_MIN_BATCH + 7
    code, out, err = _cli(capsys, *_panda_args(N), "--json", "--out", tmp_path / "a.npz")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["columns"] == str(tmp_path / "a.npz")
    with np.load(tmp_path / "a.npz") as f:
        np.testing.assert_array_equal(f["fault_tolerance"],
                                      [s["fault_tolerance"] for s in doc["samples"]])
        np.testing.assert_array_equal(f["configurations"], [s["q"] for s in doc["samples"]])
    code, out2, err = _cli(capsys, *_panda_args(N), "--json", "--workers", 2)
    assert code == 0, err
    doc2 = json.loads(out2)
    doc.pop("columns")
    assert doc2 == doc  # identical, to the last bit
    from ftdesign.analysis import sample_configurations
    from tests._extras import example_urdf

    chain = load_urdf(str(example_urdf("panda")), "panda_hand_tcp")
    whole = analyze_configurations(chain, sample_configurations(chain, N, 0), task="full")
    assert doc["summary"] == json.loads(json.dumps(to_jsonable(summarize(
        whole, threshold=0.02).to_dict())))


def test_cli_backends_agree(capsys):
    docs = {}
    for backend in ("numba", "numpy"):
        code, out, err = _cli(capsys, *_panda_args(AUTO_MIN_BATCH), "--json", "--backend",
                              backend)
        assert code == 0, err
        docs[backend] = json.loads(out)
    a = np.array([s["post_failure_sigma_min"] for s in docs["numba"]["samples"]])
    b = np.array([s["post_failure_sigma_min"] for s in docs["numpy"]["samples"]])
    np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12 * np.abs(b).max())


def test_cli_refusals(capsys, monkeypatch):
    code, _, err = _cli(capsys, *_panda_args(10), "--workers", 2, "--scheduler", "tcp://x:1")
    assert code == 2 and "give either --workers or --scheduler, not both" in err
    code, _, err = _cli(capsys, *_panda_args(10), "--out", "a.csv")
    assert code == 2 and "--out must name a .npz file" in err
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "numba" else real(name, *a))
    code, _, err = _cli(capsys, *_panda_args(10), "--backend", "numba")
    assert code == 2 and "pip install 'ftdesign[fast]'" in err
