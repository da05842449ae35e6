"""The README's Quick start, as a user runs it: its first command, and what it must give.

``python .ci/quickstart.py line README.md`` prints the first command of the README's
"Quick start" code block, exactly as written (CI runs it with bash in a fresh virtual
environment made from a clean checkout).

``python .ci/quickstart.py check report/results.json`` then checks what that command
promises: every published result matched, and every report section present, the
"Beyond the paper" ones included, none skipped for a missing extra. Exits 1 with the
reasons otherwise. It imports ftdesign, so run it with the fresh environment's python.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path


def first_command(readme: str) -> str:
    """The first non-empty line of the first code block under ``## Quick start``."""
    section = re.search(r"^## Quick start\s*$(.*?)(?=^## |\Z)", readme, re.M | re.S)
    if section is None:
        raise SystemExit("README.md has no '## Quick start' section")
    block = re.search(r"^```[a-z]*\n(.*?)^```", section.group(1), re.M | re.S)
    lines = [ln for ln in (block.group(1) if block else "").splitlines() if ln.strip()]
    if not lines:
        raise SystemExit("the Quick start section of README.md has no code block")
    return lines[0]


def problems(doc: dict) -> list[str]:
    """What is wrong with a results.json for the Quick start's promise."""
    from ftdesign.report.build import discover_sections

    out = []
    if not doc.get("passed"):
        out.append("results.json says passed: false")
    out += [f"row {r['section']} {r['where']}: {r['item']} does not match"
            for r in doc["rows"] if not r["passed"]]
    out += [f"{e['kind']} {e['where']}: {e['status']}" for e in doc["coverage"]
            if e["status"] != "pass"]
    ran = {s["section"]: s for s in doc["sections"]}
    for mod in discover_sections():
        sec = ran.get(mod.SECTION_ID)
        if sec is None:
            out.append(f"section {mod.SECTION_ID} ({mod.TITLE}) is not in the report")
        elif sec["skipped"]:
            out.append(f"section {mod.SECTION_ID} ({mod.TITLE}) skipped: {sec['skipped']}")
    if not any(s["title"].startswith("Beyond the paper") for s in doc["sections"]):
        out.append("no 'Beyond the paper' section in the report")
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] not in ("line", "check"):
        print(__doc__, file=sys.stderr)
        return 2
    if argv[0] == "line":
        print(first_command(Path(argv[1]).read_text(encoding="utf-8")))
        return 0
    found = problems(json.loads(Path(argv[1]).read_text(encoding="utf-8")))
    for p in found:
        print(f"quick start: {p}", file=sys.stderr)
    if not found:
        print("quick start: every published result matched, every section present")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
