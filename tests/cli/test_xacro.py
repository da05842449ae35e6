"""ftdesign analyze --xacro. The test model and its fixture are tests/interop/test_xacro.py's."""

from __future__ import annotations

import pytest

from tests.interop import test_xacro as model

arm = model.arm  # the fixture


def test_cli_analyze_xacro(arm, capsys):
    import json

    from ftdesign.cli.main import main

    assert main(["analyze", "--xacro", str(arm), "--xacro-arg", "reach:=0.75", "--ee", "tcp",
                 "--task", "position", "--samples", "30", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["robot"]["format"] == "xacro"
    assert doc["robot"]["xacro_args"] == {"reach": "0.75"}
    assert doc["robot"]["name"] == "xacro_arm" and len(doc["robot"]["joints"]) == 4


@pytest.mark.parametrize("args, match", [
    (["--xacro-arg", "raech:=1", "--ee", "tcp"], "raech are neither declared nor used"),
    (["--ee", "tcp", "--xacro-arg", "reach=1"], "must look like NAME:=VALUE"),
    ([], "--xacro needs --ee FRAME"),
])
def test_cli_analyze_xacro_user_errors(arm, capsys, args, match):
    from ftdesign.cli.main import main

    assert main(["analyze", "--xacro", str(arm), *args]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1, err


def test_cli_xacro_arg_needs_xacro(capsys, tmp_path):
    from ftdesign.cli.main import main

    dh = tmp_path / "arm.csv"
    dh.write_text("a,alpha,d\n1,0,0\n1,0,0\n1,0,0\n")
    assert main(["analyze", "--dh", str(dh), "--xacro-arg", "x:=1"]) == 2
    assert "--xacro-arg goes with --xacro FILE" in capsys.readouterr().err
