"""Class 3 of issue 12: no silent NaN, no silent loss of precision.

Every measure is scale-equivariant over the whole double range (``F(cJ) = c F(J)``, the
relative manipulability is scale-invariant); realization verifies to a tolerance relative
to the Jacobian's scale and refuses, in one line, a scale a robot cannot be built at;
complex ``.npy`` Jacobians and JSON booleans are refused.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ftdesign.interop.matrix import load_jacobian, load_matrix
from ftdesign.measures import (
    analyze_jacobian,
    fault_tolerance,
    post_failure_sigma_min,
    post_failure_singular_values,
    relative_manipulability,
    singular_values,
    worst_case,
)

from ._helpers import assert_one_line_error, run

EXAMPLE = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
F_EXAMPLE = (2 * (np.sqrt(5) - 1) / 2 + 1) / 3  # sigma_min after each failure: 0.618, 0.618, 1


@st.composite
def jacobians(draw):
    """A well-scaled random m x n Jacobian (largest entry about 1) and a failure count."""
    m = draw(st.integers(1, 4))
    n = m + draw(st.integers(1, 3))
    J = np.random.default_rng(draw(st.integers(0, 2**32 - 1))).uniform(-1, 1, (m, n))
    k = draw(st.integers(1, n - m))
    return J / np.abs(J).max(), k


@given(jacobians(), st.floats(-300, 300))
def test_every_measure_is_scale_equivariant(Jk, exponent):
    J, k = Jk
    c = 10.0 ** exponent
    cJ = J * c
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, underflow or invalid-value warning
        pairs = [
            (singular_values(cJ), singular_values(J)),
            (post_failure_singular_values(cJ, k), post_failure_singular_values(J, k)),
            (post_failure_sigma_min(cJ, k), post_failure_sigma_min(J, k)),
            (fault_tolerance(cJ, None, k), fault_tolerance(J, None, k)),
            (worst_case(cJ, k), worst_case(J, k)),
        ]
        rel_c, rel = relative_manipulability(cJ, k), relative_manipulability(J, k)
    for scaled, plain in pairs:
        assert np.all(np.isfinite(scaled))
        # F(cJ) = c F(J), to rounding relative to the largest singular value
        np.testing.assert_allclose(scaled / c, plain, rtol=0, atol=1e-9)
    fine = np.isfinite(rel)
    np.testing.assert_array_equal(np.isfinite(rel_c), fine)
    np.testing.assert_allclose(rel_c[fine], rel[fine], rtol=0, atol=1e-9)


@pytest.mark.parametrize("s", [1e-300, 1e-160, 1e-155, 1e154, 1e200, 1e300])
def test_issue_example_keeps_every_digit(s):
    a = analyze_jacobian(EXAMPLE * s)
    np.testing.assert_allclose(a.fault_tolerance / s, F_EXAMPLE, rtol=1e-14)
    np.testing.assert_allclose(a.post_failure_sigma_min / s,
                               [(np.sqrt(5) - 1) / 2] * 2 + [1.0], rtol=1e-14)
    # each reduced 2 x 2 Jacobian has |det| = 1, and sqrt(det(J J^T)) = sqrt(3)
    np.testing.assert_allclose(a.relative_manipulability, [1 / np.sqrt(3)] * 3, rtol=1e-13)


@pytest.mark.parametrize("s", [1e-300, 1e200])
def test_cli_analyze_of_a_scaled_jacobian_is_not_null(tmp_path, capsys, s):
    path = tmp_path / "J.json"
    path.write_text(json.dumps((EXAMPLE * s).tolist()))
    code, out, err = run(capsys, ["analyze", "--jacobian", path, "--json"])
    assert code == 0 and err == "", err
    doc = json.loads(out)
    assert doc["fault_tolerance"] == pytest.approx(F_EXAMPLE * s, rel=1e-14)
    for f in doc["failure_sets"]:  # the reduced manipulability (degree 2) may leave the range
        assert f["sigma_min"] == pytest.approx((np.sqrt(5) - 1) / 2 * s, rel=1e-14) or \
            f["sigma_min"] == pytest.approx(s, rel=1e-14)
        assert f["relative_manipulability"] == pytest.approx(1 / np.sqrt(3), rel=1e-13)
    assert "NaN" not in out


@pytest.mark.parametrize("robot, probabilities, sigma", [
    ("positioning", ["1", "1", "1", "1"], "1e160"),
    ("planar", ["1", "1", "1"], "1e200"),
    ("planar", ["1", "1", "1"], "1e150"),
    ("planar", ["0.2", "0.3", "0.5", "0.1"], "1e-200"),
    ("positioning", ["0.2", "0.3", "0.5", "0.1", "0.4"], "1e250"),
])
def test_design_at_extreme_scales_verifies_relatively(capsys, robot, probabilities, sigma):
    code, out, err = run(capsys, ["design", "--robot", robot, "--probabilities",
                                  *probabilities, "--sigma", sigma, "--json"])
    assert code == 0 and err == "", err
    doc = json.loads(out)
    s = float(sigma)
    J = np.array(doc["jacobian"])
    np.testing.assert_allclose(np.linalg.svd(J / s, compute_uv=False), 1.0, rtol=1e-12)
    assert doc["verification_error"] <= 1e-9 * s
    code, out, err = run(capsys, ["design", "--robot", robot, "--probabilities",
                                  *probabilities, "--json"])
    unit = json.loads(out)  # the same design at sigma = 1: every length scales by s
    assert doc["fault_tolerance"] / s == pytest.approx(unit["fault_tolerance"], rel=1e-12)
    for lk, lk1 in zip(doc["dh"], unit["dh"], strict=True):
        assert lk["a"] / s == pytest.approx(lk1["a"], rel=1e-9, abs=1e-12)
        assert lk["alpha"] == pytest.approx(lk1["alpha"], abs=1e-9)


@pytest.mark.parametrize("sigma", ["1e305", "1e-305", "4e-320"])
def test_unrepresentable_scale_is_one_line(capsys, sigma):
    code, _, err = run(capsys, ["design", "--robot", "planar", "--probabilities", "1", "1",
                                "1", "--sigma", sigma])
    assert_one_line_error(code, err, "--sigma")


def test_complex_npy_is_refused(tmp_path):
    np.save(tmp_path / "J.npy", EXAMPLE + 1e-3j)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="complex"):
            load_jacobian(tmp_path / "J.npy")


@pytest.mark.parametrize("doc", [[[True, 0, 1], [0, 1, 1]], {"jacobian": [[1, 0, False],
                                                                          [0, 1, 1]]}])
def test_json_booleans_are_refused(tmp_path, doc):
    (tmp_path / "J.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="true/false"):
        load_jacobian(tmp_path / "J.json")


def test_json_booleans_in_configurations_are_refused(tmp_path):
    (tmp_path / "q.json").write_text("[[0.1, true, 0.3]]")
    with pytest.raises(ValueError, match="true/false"):
        load_matrix(tmp_path / "q.json")


def test_cli_refuses_a_complex_jacobian_in_one_line(tmp_path, capsys):
    np.save(tmp_path / "J.npy", EXAMPLE.astype(complex))
    code, _, err = run(capsys, ["analyze", "--jacobian", tmp_path / "J.npy"])
    assert_one_line_error(code, err, "J.npy", "complex")
