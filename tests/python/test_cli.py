"""The command line: subcommands run, errors are one line and a non-zero exit."""

import json

from evite import arenas
from evite.cli import main


def test_arenas_check_passes_on_shipped_arenas(capsys):
    assert main(["arenas", "--check"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(arenas.shipped()) >= 4
    assert all(line.startswith("ok ") for line in lines)


def test_simulate_writes_its_outputs(tmp_path, capsys):
    assert main(["simulate", "--arenas", "maze", "--epochs", "2", "--steps", "200", "--out", str(tmp_path)]) == 0
    lines = (tmp_path / "coverage.csv").read_text().splitlines()
    assert lines[0] == "epoch,p1,p2,collisions" and len(lines) == 3
    assert (tmp_path / "path.png").stat().st_size > 1000


def test_bench_sim_prints_json(capsys):
    assert main(["bench", "sim", "--total-steps", "2000", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["robots"] == 1 and r["steps"] == 2000 and r["steps_per_s"] > 0


def test_unknown_arena_is_one_line_and_exit_2(capsys):
    assert main(["simulate", "--arenas", "nowhere", "--out", "/tmp/x"]) == 2
    err = capsys.readouterr().err
    assert "unknown arena 'nowhere'" in err and "Traceback" not in err
