"""A mutation run of some modules keeps the other modules' rows and survivors from the recorded report
(tests/mutation/recorded.py, read by both mutation scripts), so that recording it drops none."""

import importlib.util
import subprocess
from pathlib import Path

spec = importlib.util.spec_from_file_location("recorded", Path(__file__).parents[1] / "mutation" / "recorded.py")
recorded = importlib.util.module_from_spec(spec)
spec.loader.exec_module(recorded)

REPORT = """# Mutation testing: the Python modules

| module | mutants | not yet run | no verdict | tested | killed | equivalent | survived | score |
| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |
| a.py | 10 | 0 | 1 | 9 | 8 | 0 | 1 | 88.9 % |
| b.py (2026-12-18) | 5 | 0 | — | 5 | 5 | 0 | 0 | 100.0 % |
| c.py (2026-12-20, earlier run) | 4 | 0 | 0 | 4 | 4 | 0 | 0 | 100.0 % |

## Survivors not listed as equivalent

### a.py:3:4 (f), core/AddNot

```diff
-x
+not x
```

- c.py:1:2 (g), lt_to_le: `a < b` → `a <= b`

## Without a verdict: the tests did not run (a collection error, pytest's own error)

- a.py:5:1 (h), core/NumberReplacer

## Entries of equivalent.toml that name no surviving mutant

None.
"""


def test_each_modules_row_survivors_and_mutants_without_a_verdict_are_kept_with_their_mark(tmp_path):
    subprocess.run(["git", "init", "-q"], cwd=tmp_path, check=True)
    path = tmp_path / "mutate.md"
    path.write_text(REPORT)
    day = recorded.recorded_day(path, tmp_path)  # never committed: the file's own day
    rows = recorded.recorded_rows(path, tmp_path, ["a.py", "b.py", "c.py", "d.py"])
    assert set(rows) == {"a.py", "b.py", "c.py"}  # d.py has no row to keep
    assert rows["a.py"] == (f"| a.py ({day}, earlier run) | 10 | 0 | 1 | 9 | 8 | 0 | 1 | 88.9 % |",
                            ["### a.py:3:4 (f), core/AddNot\n\n```diff\n-x\n+not x\n```\n"],
                            ["- a.py:5:1 (h), core/NumberReplacer"])
    assert rows["b.py"][0].startswith("| b.py (2026-12-18) | 5 |") and rows["b.py"][1:] == ([], [])
    assert rows["c.py"] == ("| c.py (2026-12-20, earlier run) | 4 | 0 | 0 | 4 | 4 | 0 | 0 | 100.0 % |",
                            ["- c.py:1:2 (g), lt_to_le: `a < b` → `a <= b`"], [])
    assert recorded.recorded_rows(tmp_path / "none.md", tmp_path, ["a.py"]) == {}
