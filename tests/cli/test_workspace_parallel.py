"""``ftdesign workspace --workers/--scheduler/--lock-samples`` on a spatial DH arm."""

import json

import pytest

from ftdesign.cli.main import main

DH = {"links": [{"a": 0.0, "alpha": 1.5707963267948966, "d": 0.3},
                {"a": 0.3, "alpha": 0.0, "d": 0.0},
                {"a": 0.3, "alpha": 1.5707963267948966, "d": 0.0},
                {"a": 0.2, "alpha": 0.0, "d": 0.0}]}


@pytest.fixture
def dh_file(tmp_path):
    path = tmp_path / "arm.json"
    path.write_text(json.dumps(DH))
    return path


def _run(capsys, *args):
    rc = main(["workspace", *args, "--json"])
    out = capsys.readouterr()
    return rc, out


def _numbers(doc):
    keep = ("pre_failure_area", "tolerant_area", "ftw_area", "expected_tolerant_area",
            "artificial_limits", "resolution", "lock_samples", "error_estimate")
    return {k: doc[k] for k in keep}


def test_workers_give_the_single_process_answer(capsys, dh_file):
    base = ["--dh", str(dh_file), "--resolution", "8", "--lock-samples", "5"]
    rc1, one = _run(capsys, *base)
    rc2, two = _run(capsys, *base, "--workers", "2")
    assert rc1 == 0 and rc2 == 0, (one.err, two.err)
    d1, d2 = json.loads(one.out), json.loads(two.out)
    assert d1["lock_samples"] == 5
    assert _numbers(d1) == _numbers(d2)


@pytest.mark.parametrize("extra, needle", [
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "either --workers or --scheduler"),
])
def test_spatial_parallel_options_refused_together(capsys, dh_file, extra, needle):
    rc, out = _run(capsys, "--dh", str(dh_file), "--resolution", "8", *extra)
    assert rc == 2 and needle in out.err and len(out.err.strip().splitlines()) == 1


@pytest.mark.parametrize("option", [["--workers", "2"], ["--lock-samples", "9"],
                                    ["--scheduler", "tcp://127.0.0.1:1"]])
def test_planar_arms_refuse_spatial_options(capsys, option):
    rc, out = _run(capsys, "--links", "1", "1", "1", "--resolution", "16", *option)
    assert rc == 2 and "is for spatial arms" in out.err
    assert len(out.err.strip().splitlines()) == 1
