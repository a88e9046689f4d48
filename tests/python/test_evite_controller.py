"""The standalone evite-controller: every user error is one line naming what is wrong, exit 2."""

import subprocess
from pathlib import Path

import pytest

import table_oracle as oracle
from evite import _core

CORPUS = Path(__file__).resolve().parents[1] / "fuzz" / "corpus"
TABLE = str(CORPUS / "trained_3x2.evtab")


def _run(binary, *args, stdin: bytes = b"", env=None):
    r = subprocess.run([binary, *args], input=stdin, capture_output=True, env=env)
    return r.returncode, r.stdout.decode("ascii"), r.stderr.decode("ascii")


def _one_line(err: str) -> str:
    assert err.count("\n") == 1 and "Traceback" not in err and "terminate" not in err, err
    return err


@pytest.mark.parametrize("command", [["sim", "--arena", "maze", "--epochs", "1", "--steps", "5", "--seed", "1"],
                                     ["loop", "--seed", "1"]])
def test_a_directory_as_table_is_refused_as_a_directory(controller_binary, tmp_path, command):
    rc, _, err = _run(controller_binary, command[0], "--table", str(tmp_path), *command[1:])
    assert rc == 2
    assert _one_line(err) == f"evite-controller: {tmp_path}: is a directory, not a table file\n"


@pytest.mark.parametrize(
    "line, fragment",
    [
        (b"1 2 3 4 5 6 7 -5000\n", "stdin line 1: '-5000' is outside [0, 4095], the raw IR range"),
        (b"1 2 3 4 5 6 7 1e38\n", "stdin line 1: '1e38' is outside [0, 4095]"),
        (b"1 2 3 4 5 6 7 4095.5\n", "'4095.5' is outside [0, 4095]"),
        (b"1 2 3 4 5 6 7 " + b"7" * 1_000_000 + b"\n", "'" + "7" * 40 + "...' is not a finite number"),
        (b"1 2 3 4 5 6 7 \xff\x00\x1b[2J\n", "'\\xff\\x00\\x1b[2J' is not a finite number (expected a raw IR value in [0, 4095])"),
        (b"1 2 3\n", "expected 8 IR values, got 3 (raw values in [0, 4095])"),
    ],
)
def test_loop_refuses_values_outside_the_ir_range_quoting_little_and_escaped(controller_binary, line, fragment):
    rc, out, err = _run(controller_binary, "loop", "--table", TABLE, "--seed", "1", stdin=line)
    assert rc == 2 and out == ""
    assert fragment in _one_line(err)
    assert len(err) < 200


def test_loop_skips_blank_lines_and_answers_every_reading(controller_binary):
    reading = b"100 200 300 400 500 600 700 4095\n"
    rc, out, err = _run(controller_binary, "loop", "--table", TABLE, "--seed", "1",
                        stdin=reading + b"\n   \n" + reading + b"\n")
    assert rc == 0, err
    assert len(out.splitlines()) == 2
    # the same readings without blank lines give the same speeds
    _, plain, _ = _run(controller_binary, "loop", "--table", TABLE, "--seed", "1", stdin=reading * 2)
    assert out == plain


def test_sim_takes_an_arena_name_and_looks_in_evite_arenas_first(controller_binary, tmp_path):
    args = ["sim", "--table", TABLE, "--epochs", "2", "--steps", "50", "--seed", "3"]
    rc, by_name, err = _run(controller_binary, *args, "--arena", "maze")
    assert rc == 0, err
    maze = Path(_core.load_arena(str(Path(__file__).resolve().parents[2] / "arenas" / "maze.arena")).source)
    _, by_path, _ = _run(controller_binary, *args, "--arena", str(maze))
    assert by_name == by_path and by_name.startswith("epoch,p1,p2,collisions\n")
    # a same-named arena in $EVITE_ARENAS wins: here, the easy arena under the name maze
    (tmp_path / "maze.arena").write_text((maze.parent / "easy.arena").read_text())
    _, overridden, _ = _run(controller_binary, *args, "--arena", "maze", env={"EVITE_ARENAS": str(tmp_path)})
    _, easy, _ = _run(controller_binary, *args, "--arena", "easy")
    assert overridden == easy != by_name
    rc, _, err = _run(controller_binary, *args, "--arena", "nowhere")
    assert rc == 2 and "unknown arena 'nowhere': not a file" in _one_line(err)


@pytest.mark.parametrize("command", ["sim", "loop"])
def test_help_of_a_command_prints_the_usage(controller_binary, command):
    rc, out, err = _run(controller_binary, command, "--help")
    assert rc == 0 and err == ""
    assert out.startswith("usage: evite-controller sim")


@pytest.mark.parametrize("flag", ["--epochs", "--steps"])
def test_zero_epochs_or_steps_are_refused_with_the_range(controller_binary, flag):
    args = {"--epochs": "1", "--steps": "5"}
    args[flag] = "0"
    rc, out, err = _run(controller_binary, "sim", "--table", TABLE, "--arena", "maze", "--seed", "1",
                        *[x for kv in args.items() for x in kv])
    assert rc == 2 and out == ""
    assert f"argument {flag} must be an integer in [1, 2147483647], got '0'" in _one_line(err)


def test_a_table_above_the_capacity_says_which_size_and_the_limit(controller_binary, tmp_path):
    cap = _core.Controller.MAX_SENSOR_CLUSTERS
    f = tmp_path / "big.evtab"
    f.write_bytes(oracle.encode(oracle.blank(cap + 1, 2, 4, 4)))  # the format holds it; the build does not
    rc, _, err = _run(controller_binary, "loop", "--table", str(f), "--seed", "1")
    assert rc == 2
    assert _one_line(err) == (f"evite-controller: {f}: table refused: table_too_large: the table needs n_s = {cap + 1} "
                              f"> {cap}, this build's capacity\n")


@pytest.mark.parametrize("flag, value, fragment", [
    ("--time-step", "0.3", "argument --time-step must be > 0 and <= 0.25, got '0.3'"),
    ("--time-step", "0", "argument --time-step must be > 0 and <= 0.25, got '0'"),
    ("--time-step", "fast", "argument --time-step must be a number > 0 and <= 0.25, got 'fast'"),
    ("--motor-noise", "-1", "argument --motor-noise must be >= 0, got '-1'"),
    ("--contact", "glue", "argument --contact must be one of slide, grip, friction, got 'glue'"),
    ("--ir-table", "webots9", "argument --ir-table must be one of webots2022, webots6, got 'webots9'"),
])
def test_sim_refuses_a_bad_world_option_naming_its_flag_and_range(controller_binary, flag, value, fragment):
    rc, out, err = _run(controller_binary, "sim", "--table", TABLE, "--arena", "easy", "--epochs", "1", "--steps", "5",
                        "--seed", "1", flag, value)
    assert rc == 2 and out == ""
    assert _one_line(err) == f"evite-controller: {fragment}\n"
