"""Issue 25 items 3, 5 and 8: the workspace's numbers at the edges of the grid and of the
floating-point range.

- A set thinner than a grid cell is never reported as 0 +- 0 "exact": its error estimate
  bounds the error (W, every W ∩ T_i and FTW), and the result says to raise the resolution.
- Link lengths whose squares leave the normal floats are refused with one line, exit 2.
- The coarsest grids (2 and 3 cells a side) give a finite error estimate that bounds the
  error.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from ftdesign.ftw.planar import check_planar_arm, planar_ftw
from ftdesign.ftw.planar.closed_form import annuli_area, full_turn_annuli

from ._helpers import assert_one_line_error, run


def _exact(lengths) -> dict[str, object]:
    """Closed-form |W|, |T_i| (each inside W) and |FTW| of a full-turn planar 3R."""
    sets = full_turn_annuli(lengths)
    return {"W": annuli_area(sets["W"]), "T": [annuli_area(t) for t in sets["T"]],
            "FTW": annuli_area(sets["FTW"])}


def _worst_error(r, exact) -> float:
    gaps = [abs(r.pre_failure_measure - exact["W"]), abs(r.ftw_measure - exact["FTW"])]
    gaps += [abs(a - b) for a, b in zip(r.tolerant_measure, exact["T"], strict=True)]
    return float(max(gaps))


@pytest.mark.parametrize("lengths,resolution", [
    ([1000, 1, 1], 16), ([1000, 1, 1], 64), ([1000, 1, 1], 7), ([50, 1, 0.5], 16),
    ([1, 1000, 1], 16), ([1, 1, 1000], 32),
])
def test_a_thin_set_has_an_error_estimate_that_bounds_its_error(lengths, resolution):
    r = planar_ftw(lengths, resolution=resolution)
    exact = _exact(lengths)
    assert _worst_error(r, exact) <= r.error_estimate
    assert r.estimate_direction != "exact"
    assert r.warnings and "raise the resolution" in r.warnings[0]
    assert r.budget.thin_set_error > 0 and any(t.error > 0 for t in r.budget.thin_sets)


def test_a_resolved_arm_keeps_its_estimate_and_its_document():
    """An arm the grid resolves gets no thin-set term, no warning, and the version-1 details."""
    r = planar_ftw([1, 1, 1], resolution=64)
    assert r.estimate_direction == "exact" and r.warnings == ()
    assert r.budget.thin_set_error == 0.0
    assert "thin_sets" not in r.to_dict()["details"]
    assert _worst_error(r, _exact([1, 1, 1])) <= r.error_estimate


def test_the_command_line_no_longer_says_zero_exact_for_a_thin_annulus(capsys):
    code, out, err = run(capsys, ["workspace", "--links", 1000, 1, 1, "--resolution", 16,
                                  "--json"])
    assert code == 0, err
    doc = json.loads(out)
    true_w = np.pi * (1002.0**2 - 998.0**2)  # 25,132.7
    assert doc["pre_failure_area"] == 0.0  # no cell centre falls in the annulus ...
    assert doc["error_estimate"] >= true_w  # ... and the estimate says so
    assert doc["estimate_direction"] == "two-sided"
    assert "raise the resolution" in doc["details"]["warnings"][0]


@pytest.mark.parametrize("resolution", [2, 3])
def test_the_coarsest_grids_give_a_finite_estimate_that_bounds_the_error(capsys, resolution):
    r = planar_ftw([1, 1, 1], resolution=resolution)
    assert np.isfinite(r.error_estimate) and np.isfinite(r.budget.grid_error_halved)
    assert _worst_error(r, _exact([1, 1, 1])) <= r.error_estimate
    code, out, err = run(capsys, ["workspace", "--links", 1, 1, 1, "--resolution", resolution,
                                  "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["error_estimate"] is not None and np.isfinite(doc["error_estimate"])


@pytest.mark.parametrize("value", ["1e-300", "1e-200", "1e300"])
def test_lengths_outside_the_float_range_are_refused_in_one_line(capsys, value):
    code, _, err = run(capsys, ["workspace", "--links", value, value, value])
    assert_one_line_error(code, err, "another unit")


def test_the_library_refuses_them_too():
    with pytest.raises(ValueError, match="between 1e-100 and 1e\\+100"):
        check_planar_arm([1e-300] * 3)
    assert check_planar_arm([1e-90] * 3).reach == pytest.approx(3e-90)


def test_a_family_scaled_to_a_tiny_total_length_is_refused_in_one_line(capsys, tmp_path):
    code, out, err = run(capsys, ["design", "--robot", "planar", "--probabilities", 0.2, 0.3,
                                  0.5, "--json"])
    assert code == 0, err
    design = tmp_path / "d.json"
    design.write_text(out)
    code, _, err = run(capsys, ["family", design, "--total-length", "1e-300"])
    assert_one_line_error(code, err, "another unit")
