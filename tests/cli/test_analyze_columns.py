"""ftdesign analyze on many configurations: --out columns, streamed --json, --workers, --backend."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

pytest.importorskip("numba", reason="needs pip install ftdesign[fast]")
pytest.importorskip("pinocchio", reason="needs pip install ftdesign[urdf]")

from ftdesign._compiled import AUTO_MIN_BATCH  # noqa: E402
from ftdesign.interop import load_urdf  # noqa: E402


def _origin(rng: np.random.Generator) -> str:
    xyz = " ".join(f"{v:.17g}" for v in rng.uniform(-0.4, 0.4, 3))
    rpy = " ".join(f"{v:.17g}" for v in rng.uniform(-np.pi, np.pi, 3))
    return f'<origin xyz="{xyz}" rpy="{rpy}"/>'


def random_urdf(seed: int, n: int) -> str:
    """A serial chain of ``n`` moving joints with fixed joints between some of them and a
    finger branch off the last link; the end effector is ``tip``."""
    rng = np.random.default_rng(seed)
    parts = ['<robot name="random">', '<link name="l0"/>']
    link = 0
    for j in range(n):
        if rng.random() < 0.3:  # a fixed joint first
            parts.append(f'<link name="f{j}"/><joint name="fx{j}" type="fixed">'
                         f'<parent link="l{link}"/><child link="f{j}"/>{_origin(rng)}</joint>')
            parent = f"f{j}"
        else:
            parent = f"l{link}"
        kind = rng.choice(["revolute", "continuous", "prismatic"])
        axis = rng.standard_normal(3) if rng.random() < 0.5 else np.eye(3)[rng.integers(3)]
        axis = axis / np.linalg.norm(axis)
        limit = '<limit lower="-2" upper="2" effort="1" velocity="1"/>' if kind != "continuous" \
            else ""
        parts.append(f'<link name="l{link + 1}"/><joint name="j{j}" type="{kind}">'
                     f'<parent link="{parent}"/><child link="l{link + 1}"/>{_origin(rng)}'
                     f'<axis xyz="{axis[0]:.17g} {axis[1]:.17g} {axis[2]:.17g}"/>{limit}</joint>')
        link += 1
    parts.append(f'<link name="tip"/><joint name="tool" type="fixed"><parent link="l{link}"/>'
                 f'<child link="tip"/>{_origin(rng)}</joint>')
    parts.append(f'<link name="finger"/><joint name="finger_joint" type="revolute">'
                 f'<parent link="l{link}"/><child link="finger"/>{_origin(rng)}'
                 f'<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                 f'</joint>')
    parts.append("</robot>")
    return "\n".join(parts)


def _per_configuration(chain, q):
    """The reference: one configuration per call (below AUTO_MIN_BATCH: pinocchio)."""
    return (np.stack([chain.jacobian(x) for x in q]),
            np.stack([chain.forward_kinematics(x) for x in q]))


def _check_against_pinocchio(chain, q):
    assert len(q) >= AUTO_MIN_BATCH
    J, T = chain.jacobian(q), chain.forward_kinematics(q)
    Jr, Tr = _per_configuration(chain, q[:40])
    scale = max(1.0, float(np.abs(Jr).max()))
    np.testing.assert_allclose(J[:40], Jr, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(T[:40], Tr, rtol=0, atol=1e-12 * scale)


def test_panda_kinematics_equal_pinocchio():
    from ftdesign.analysis import sample_configurations
    from tests._extras import example_urdf

    chain = load_urdf(str(example_urdf("panda")), "panda_hand_tcp")
    assert chain._serial is not None
    _check_against_pinocchio(chain, sample_configurations(chain, AUTO_MIN_BATCH, 1))


@given(st.integers(0, 2**32 - 1), st.integers(1, 8))
def test_random_urdf_kinematics_equal_pinocchio(seed, n):
    chain = load_urdf(random_urdf(seed, n), "tip", text=True)
    assert chain.n == n
    rng = np.random.default_rng(seed)
    q = rng.uniform(-2.0, 2.0, (AUTO_MIN_BATCH, n))
    _check_against_pinocchio(chain, q)


def test_batched_shape_is_kept():
    chain = load_urdf(random_urdf(0, 4), "tip", text=True)
    q = np.random.default_rng(0).uniform(-1, 1, (2, AUTO_MIN_BATCH // 2, 4))
    assert chain.jacobian(q).shape == (2, AUTO_MIN_BATCH // 2, 6, 4)
    assert chain.forward_kinematics(q).shape == (2, AUTO_MIN_BATCH // 2, 4, 4)


# --- chunked, parallel and streamed analyses ----------------------------------------------

import json  # noqa: E402

from ftdesign.analysis import analyze_configurations, summarize  # noqa: E402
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
