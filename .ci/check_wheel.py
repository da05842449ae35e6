"""List a built ftdesign wheel and check that it ships the whole package.

Every file of the source package ``src/ftdesign`` under version control (modules,
``py.typed``, the JSON schemas under ``schemas/``, the 3-D viewer's assets under
``viewer/assets/``) must be in the wheel, and the wheel must hold nothing outside the
package but its metadata. Exits 1 with the
missing or unexpected names.

Usage: python .ci/check_wheel.py dist/ftdesign-*.whl
"""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "src" / "ftdesign"


def source_files() -> list[Path]:
    """The package's files under version control (caches written by a run are not)."""
    out = subprocess.run(["git", "ls-files", "-z", "--", str(PACKAGE)], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    return [ROOT / name for name in out.split("\0") if name]


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: check_wheel.py WHEEL", file=sys.stderr)
        return 2
    with zipfile.ZipFile(argv[0]) as whl:
        names = set(whl.namelist())
    shipped = {n for n in names if n.startswith("ftdesign/")}
    expected = {"ftdesign/" + p.relative_to(PACKAGE).as_posix() for p in source_files()}
    missing = sorted(expected - shipped)
    other = sorted(n for n in names - shipped if ".dist-info/" not in n)
    schemas = sorted(n for n in shipped if n.startswith("ftdesign/schemas/")
                     and n.endswith(".json"))
    assets = sorted(n for n in shipped if n.startswith("ftdesign/viewer/assets/"))
    print(f"{argv[0]}: {len(shipped)} package files, {len(schemas)} JSON schemas, "
          f"{len(assets)} viewer assets")
    for n in schemas + assets:
        print(f"  {n}")
    required = {"ftdesign/py.typed", "ftdesign/viewer/assets/viewer.js",
                "ftdesign/viewer/assets/common.js",
                "ftdesign/viewer/assets/task.js",
                "ftdesign/viewer/assets/vendor/three/three.core.js",
                "ftdesign/viewer/assets/vendor/three/three.module.js",
                "ftdesign/viewer/assets/vendor/three/LICENSE"}
    problems = [f"missing from the wheel: {n}" for n in missing + sorted(required - shipped)]
    problems += [f"outside the package: {n}" for n in other]
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
