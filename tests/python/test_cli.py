"""The command line: subcommands run, errors are one line and a non-zero exit."""

import json

import pytest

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
    # the references measured beside it, and the ratios are the loop's speed over theirs
    assert r["floor_steps_per_s"] > 0 and r["raw_box2d_steps_per_s"] > 0
    assert r["ratio_to_floor"] == r["steps_per_s"] / r["floor_steps_per_s"]
    assert r["ratio_to_raw_box2d"] == r["steps_per_s"] / r["raw_box2d_steps_per_s"]


def test_bench_sim_of_many_robots_prints_their_cost_against_one(capsys):
    assert main(["bench", "sim", "--arenas", "field", "--robots", "4", "--total-steps", "500", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["robots"] == 4 and r["one_robot_steps_per_s"] > 0
    assert r["per_robot_cost_vs_one"] == r["one_robot_steps_per_s"] / r["steps_per_s"]
    assert "floor_steps_per_s" not in r


def test_unknown_arena_is_one_line_and_exit_2(capsys):
    assert main(["simulate", "--arenas", "nowhere", "--out", "/tmp/x"]) == 2
    err = capsys.readouterr().err
    assert "unknown arena 'nowhere'" in err and "Traceback" not in err


def test_one_rule_for_out_in_every_command(tmp_path, capsys):
    # a file is no folder; a folder that holds something is refused without --resume or --force
    afile = tmp_path / "file"
    afile.write_text("x")
    full = tmp_path / "full"
    full.mkdir()
    (full / "old.txt").write_text("a result from before")
    tiny = ["--epochs", "1", "--steps", "20"]
    for out in (afile, full):
        assert main(["simulate", *tiny, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert str(out) in err and err.count("\n") == 1 and "Traceback" not in err
        assert main(["evolve", "--generations", "1", "--steps", "20", "--out", str(out)]) == 2
        assert str(out) in capsys.readouterr().err
    assert (full / "old.txt").is_file()
    # --force clears the folder first
    assert main(["simulate", *tiny, "--force", "--out", str(full)]) == 0
    assert not (full / "old.txt").exists() and (full / "coverage.csv").is_file()


def test_an_out_that_cannot_be_made_is_one_line_naming_the_path(tmp_path, capsys):
    # a folder inside a file cannot be created, whoever runs the test (root writes into read-only folders)
    afile = tmp_path / "file"
    afile.write_text("x")
    assert main(["simulate", "--epochs", "1", "--steps", "20", "--out", str(afile / "demo")]) == 2
    err = capsys.readouterr().err
    assert str(afile) in err and err.count("\n") == 1 and "Traceback" not in err


def test_version():
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0


def test_bench_steps_calls_the_controller_once_a_step_on_the_readings_in_turn():
    import numpy as np

    from evite import _core

    class Counting(_core.RobotController):
        def __init__(self):
            super().__init__()
            self.seen, self.decisions = [], 0

        def act(self, ir):
            self.seen.append(ir.copy())
            return (1.0, 2.0)

        def last_decision(self):
            self.decisions += 1
            return None

    readings = np.arange(7 * 8, dtype=np.float32).reshape(7, 8)
    c = Counting()
    assert _core.bench_steps(c, readings, 30) > 0
    assert len(c.seen) == c.decisions == 30
    np.testing.assert_array_equal(np.stack(c.seen), readings[np.arange(30) % 7])


@pytest.mark.slow
@pytest.mark.parametrize("method, python", [("plugin_methods:spin", True), ("braitenberg", False)])
def test_bench_controller_of_a_method_prints_its_step_beside_the_cpp_controllers(capsys, method, python):
    assert main(["bench", "controller", "--method", method, "--total-steps", "3000", "--json", "--no-progress"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["method"] == method and r["python"] is python and r["steps"] == 3000 and r["n_s"] > 0
    for k in ("ns_per_step", "evite_ns_per_step", "run_steps_per_s", "evite_run_steps_per_s"):
        assert r[k] > 0
    assert r["step_ratio_to_evite"] == r["ns_per_step"] / r["evite_ns_per_step"]
    assert r["run_ratio_to_evite"] == r["evite_run_steps_per_s"] / r["run_steps_per_s"]
