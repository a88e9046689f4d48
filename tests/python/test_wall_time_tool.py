"""tools/wall_time.py: a command timed once and its row recorded, the rows of other days replaced, a failing command
or a damaged record leaving the record as it was."""

import sys

import pytest
from conftest import load_tool


@pytest.fixture(scope="module")
def tool():
    return load_tool("wall_time", "wall_time_tool")


def _rows(tool, path):
    return tool.read_record(path)


def test_a_timed_command_adds_one_row_and_drops_the_same_measurement_of_other_days(tool, tmp_path):
    record = tmp_path / "times.toml"
    old = {"what": "make run", "load": "idle", "seconds": 60.0, "date": "2000-01-01", "machine": "m", "command": "x"}
    other = dict(old, load="beside two test jobs")
    tool.write_record(record, [old, other])
    assert tool.main(["--what", "make run", "--load", "idle", "--record", str(record), "--",
                      sys.executable, "-c", "import time; time.sleep(0.2)"]) == 0
    rows = _rows(tool, record)
    assert [r["load"] for r in rows] == ["beside two test jobs", "idle"]
    new = rows[1]
    assert new["date"] != "2000-01-01" and 0.2 <= new["seconds"] < 30 and "-core " in new["machine"]
    assert new["command"].endswith("time.sleep(0.2)")
    # a second measurement of the same day is kept beside the first
    assert tool.main(["--what", "make run", "--load", "idle", "--record", str(record), "--", "true"]) == 0
    assert [r["load"] for r in _rows(tool, record)] == ["beside two test jobs", "idle", "idle"]


def test_a_failing_command_records_nothing_and_gives_its_status(tool, tmp_path, capsys):
    record = tmp_path / "times.toml"
    assert tool.main(["--what", "w", "--load", "idle", "--record", str(record), "--", "false"]) == 1
    assert not record.exists()
    assert "exited with 1; nothing recorded" in capsys.readouterr().err


def test_a_damaged_record_is_refused_naming_it_before_the_command_runs(tool, tmp_path):
    record = tmp_path / "times.toml"
    record.write_text('[[time]]\nwhat = "w"\n')
    marker = tmp_path / "ran"
    with pytest.raises(SystemExit, match=r"times.toml: row 1 lacks load, seconds, date, machine, command"):
        tool.main(["--what", "w", "--load", "idle", "--record", str(record), "--", "touch", str(marker)])
    assert not marker.exists()
    record.write_text("not = = toml")
    with pytest.raises(SystemExit, match=r"times.toml: not TOML"):
        tool.main(["--what", "w", "--load", "idle", "--record", str(record), "--", "true"])


def test_the_record_of_the_docs_reads_back_with_every_column(tool):
    rows = tool.read_record(tool.RECORD)
    assert {"make run", "make check", "make test"} <= {r["what"] for r in rows}
