"""The fast paths of the robot analysis equal their reference paths.

- The batched (numba) kinematics of URDF chains against pinocchio's per-configuration
  frame Jacobians and placements, to 1e-12, on the Panda and on random URDFs with
  unaligned, continuous and prismatic joints, fixed joints and side branches.
- The workspace analysis on the numba backend against the numpy backend.
"""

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

import io  # noqa: E402
import json  # noqa: E402

from ftdesign.analysis import analyze_configurations, summarize  # noqa: E402
from ftdesign.analysis.large import (  # noqa: E402
    ColumnWriter,
    SummaryAccumulator,
    analyze_in_chunks,
    write_json_document,
)
from ftdesign.outputs import to_jsonable  # noqa: E402


def _dh_5r():
    from ftdesign.interop.dh import dh_chain
    from ftdesign.kinematics import DHLink, DHRobot

    links = (DHLink(0.4, 0.0, 0.0), DHLink(0.3, 0.0, 0.0), DHLink(0.3, 0.0, 0.0),
             DHLink(0.2, 0.0, 0.0), DHLink(0.1, 0.0, 0.0))
    return dh_chain(DHRobot(links, name="5R"))


def _configurations(N, n, seed=0):
    q = np.random.default_rng(seed).uniform(-3, 3, (N, n))
    q[N // 2] = q[N // 3]  # a tie in F: the stable order must hold across chunks
    return q


def _jsonable(doc):
    return json.loads(json.dumps(to_jsonable(doc)))


@pytest.mark.parametrize("task, k, p, chunk", [
    ("planar", 1, None, 7), ("planar", 2, [0.1, 0.0, 0.3, 0.2, 0.4], 50),
    ("planar", 3, [0.1, 0.2, 0.3, 0.2, 0.4], 1000)])
def test_chunked_summary_and_document_equal_the_whole(task, k, p, chunk):
    chain = _dh_5r()
    q = _configurations(300, chain.n)
    whole = analyze_configurations(chain, q, task=task, probabilities=p, failures=k)
    for threshold, top in ((None, 5), (0.05, 3), (0.0, 0)):
        acc = SummaryAccumulator(top)
        parts = []
        for start, a in analyze_in_chunks(chain, q, task=task, probabilities=p, failures=k,
                                          chunk=chunk):
            acc.add(start, a)
            parts.append(a)
        assert acc.samples == len(q)
        expected = _jsonable({**whole.to_dict(), "summary": summarize(
            whole, threshold=threshold, top=top).to_dict()})
        assert _jsonable(acc.summary_dict(threshold)) == expected["summary"]
        out = io.StringIO()
        summary = acc.summary_dict(threshold)
        write_json_document(out, acc.head_dict(), "samples", parts,
                            lambda s=summary: {"summary": s})
        assert json.loads(out.getvalue()) == expected


def test_columns_file_equals_the_analysis(tmp_path):
    chain = _dh_5r()
    q = _configurations(130, chain.n)
    whole = analyze_configurations(chain, q, task="planar", failures=2)
    writer = ColumnWriter(tmp_path / "a.npz", len(q))
    for start, a in analyze_in_chunks(chain, q, task="planar", failures=2, chunk=40):
        writer.add(start, a)
    assert writer.close() == tmp_path / "a.npz"
    with np.load(tmp_path / "a.npz") as f:
        for name in ColumnWriter.COLUMNS:
            record = whole if name in ("configurations", "poses") else whole.analysis
            np.testing.assert_array_equal(f[name], np.asarray(getattr(record, name)))
        np.testing.assert_array_equal(f["failure_sets"], whole.analysis.failure_sets + 1)
        assert str(f["schema"]) == "ftdesign/analyze-columns/1"
        assert f["joint_names"].tolist() == list(chain.joint_names)
    assert [p.name for p in tmp_path.iterdir()] == ["a.npz"]  # no temporary left


def test_columns_out_of_order_is_refused(tmp_path):
    chain = _dh_5r()
    q = _configurations(20, chain.n)
    writer = ColumnWriter(tmp_path / "a.npz", 20)
    (_, a), (s2, b) = list(analyze_in_chunks(chain, q, task="planar", chunk=10))
    with pytest.raises(ValueError, match="in order: expected row 0, got 10"):
        writer.add(s2, b)
    writer.abort()
    assert not (tmp_path / "a.npz").exists()


def test_workers_and_dask_give_identical_results():
    chain = load_urdf(random_urdf(7, 7), "tip", text=True)
    q = np.random.default_rng(1).uniform(-2, 2, (3 * AUTO_MIN_BATCH, 7))
    one = [a for _, a in analyze_in_chunks(chain, q, task="full", chunk=AUTO_MIN_BATCH)]
    two = [a for _, a in analyze_in_chunks(chain, q, task="full", chunk=AUTO_MIN_BATCH,
                                           workers=2)]
    distributed = pytest.importorskip("distributed", reason="needs pip install ftdesign[dask]")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        dask = [a for _, a in analyze_in_chunks(chain, q, task="full", chunk=AUTO_MIN_BATCH,
                                                scheduler=cluster.scheduler_address)]
    for other in (two, dask):
        for a, b in zip(one, other, strict=True):
            np.testing.assert_array_equal(a.poses, b.poses)
            for name in ("post_failure_sigma_min", "fault_tolerance", "singular_values",
                         "bound"):
                np.testing.assert_array_equal(getattr(a.analysis, name),
                                              getattr(b.analysis, name))


def test_sampled_chunks_equal_the_sampled_configurations():
    from ftdesign.analysis import sample_configurations
    from ftdesign.analysis.large import SampledConfigurations

    chain = _dh_5r()
    q = sample_configurations(chain, 103, 4)
    got = [a.configurations for _, a in analyze_in_chunks(
        chain, SampledConfigurations(chain, 103, 4), task="planar", chunk=10)]
    np.testing.assert_array_equal(np.concatenate(got), q)
