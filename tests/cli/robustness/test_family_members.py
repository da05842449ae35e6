"""Issue 25 item 9: ``family --members 1 1`` measured and ranked the same member twice.

A family member is one robot; choosing it twice is refused, in the library
(:meth:`ftdesign.family.Family.select`) and therefore in the command, with one line.
"""

from __future__ import annotations

import json

import pytest

from ftdesign import isotropic_jacobian, realize_planar
from ftdesign.family import enumerate_family

from ._helpers import assert_one_line_error, run


def test_select_refuses_a_member_chosen_twice():
    fam = enumerate_family("planar", isotropic_jacobian(2, [1, 1, 1]))
    assert [m.index for m in fam.select([2, 0]).members] == [2, 0]
    with pytest.raises(ValueError, match=r"distinct.*\[0, 0\]"):
        fam.select([0, 0])
    with pytest.raises(ValueError, match="distinct"):
        fam.select([1, 2, 1])


def test_family_members_repeated_is_one_line_and_nothing_is_measured(capsys, tmp_path):
    doc = realize_planar(isotropic_jacobian(2, [0, 1, 0])).to_dict()
    doc["probabilities"] = [0.0, 1.0, 0.0]
    design = tmp_path / "design.json"
    design.write_text(json.dumps(doc))
    code, out, err = run(capsys, ["family", design, "--members", 1, 1, "--preset", "quick",
                                  "--workers", 1, "--json"])
    assert_one_line_error(code, err, "--members", "twice")
    assert out == ""
