"""The rows of a recorded mutation report (docs/results/mutate-*.md), which a run of some modules keeps for the
others: each module's row, marked "(DAY, earlier run)" with the day the report was committed, and the lines or
sections of its survivors and of its mutants without a verdict. Read by cpp_mutants.py and python_mutants.py."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

#: how a kept row's module is marked: "(2026-12-24, earlier run)", or the bare day of an older report
MARK = r" \(\d{4}-\d\d-\d\d(?:, earlier run)?\)"


def recorded_day(path: Path, root: Path) -> str:
    """The day the report was last committed (the file's own time when it never was)."""
    day = subprocess.run(["git", "log", "-1", "--format=%cs", "--", str(path.relative_to(root))], cwd=root,
                         capture_output=True, text=True).stdout.strip()
    return day or time.strftime("%Y-%m-%d", time.gmtime(path.stat().st_mtime))


def recorded_rows(path: Path, root: Path, modules) -> dict[str, tuple[str, list[str], list[str]]]:
    """{module: (its row, its survivors, its mutants without a verdict)} of the report at ``path``, for the modules
    named: a survivor is a "- MODULE:..." line or a "### MODULE:..." section (to the next heading), and is one of the
    survivors or of the mutants without a verdict by the "## " heading it lies under. A row marked already keeps its
    mark; an unmarked one gets the report's day."""
    if not path.is_file():
        return {}
    day = recorded_day(path, root)
    heading, rows, owner = "", {}, None
    for line in path.read_text().splitlines():
        if line.startswith("## "):
            heading, owner = line, None
            continue
        kind = 1 if heading.startswith("## Survivors") else 2
        for name in modules:
            if re.match(rf"\| {re.escape(name)}(?:{MARK})? \|", line):
                cells = line.split(" | ", 1)
                mark = cells[0] if cells[0] != f"| {name}" else f"| {name} ({day}, earlier run)"
                rows[name] = (f"{mark} | {cells[1]}", [], [])
                break
            if name in rows and re.match(rf"(- |### ){re.escape(name)}:\d", line):
                owner = (name, kind) if line.startswith("### ") else None
                rows[name][kind].append(line)
                break
        else:
            if line.startswith("### "):
                owner = None
            elif owner is not None:
                rows[owner[0]][owner[1]][-1] += "\n" + line
    return rows
