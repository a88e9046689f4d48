"""Bad input, table by table: arena files, table files, evite-controller loop lines, and runs refused before any work.

Every case asserts the exit code, one line of stderr naming the file and the
field at fault, no traceback, and an output folder left exactly as it was; a
refused run into an --out that does not exist makes no folder at all.
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import table_oracle as oracle
from evite import _core, outputs
from evite.cli import main
from mounts import read_only

#: each case runs a command in a subprocess: make test runs every case, make check these (one or two a table), so
#: that a change which breaks the refusals is seen in the fast loop
SAMPLE = {"binary", "unknown_key", "reproduce_workers", "reproduce_workers_above_cores", "crc", "nan"}


def _cases(cases):
    """The cases of a table as pytest parameters, those outside SAMPLE marked slow."""
    return [pytest.param(*c, id=c[0], marks=() if c[0] in SAMPLE else pytest.mark.slow) for c in cases]

ARENA_HEAD = "evite-arena 1\nname t\nunits m\n"
GOOD_REST = "bounds 0 0 1 1\nstart 0.5 0.5 90\nbox 0 0 1 1\n"

#: (case, file content, or None for a directory, what stderr must hold beside the file name)
ARENA_CASES = [
    ("binary", bytes(range(256)) * 4, "not an arena file: byte 0x00 at offset 0 is not UTF-8 text"),
    ("utf16", "evite-arena 1\n".encode("utf-16"), "not an arena file: byte 0xff at offset 0"),
    ("directory", None, "is a directory, not an arena file"),
    ("empty", b"", "empty file: expected 'evite-arena <version>'"),
    ("no_format_line", b"name t\n" + GOOD_REST.encode(), ":1: key 'name': the file must start with 'evite-arena <version>'"),
    ("version", b"evite-arena 9\n", ":1: key 'evite-arena': unknown format version 9"),
    ("missing_start", (ARENA_HEAD + "bounds 0 0 1 1\nbox 0 0 1 1\n").encode(), ": key 'start': missing key"),
    ("unknown_key", (ARENA_HEAD + GOOD_REST + "door 1 2\n").encode(), ":7: key 'door': unknown key"),
    ("not_a_number", (ARENA_HEAD + "bounds 0 0 1 one\n").encode(), ":4: key 'bounds': 'one' is not a finite number"),
    ("huge_bounds", (ARENA_HEAD + "bounds 0 0 1e6 1e6\n").encode(), ":4: key 'bounds': 1e+06 is beyond the limit"),
    ("absurd_bounds", (ARENA_HEAD + "bounds -1e300 -1e300 1e300 1e300\n").encode(), ":4: key 'bounds': -1e+300 is beyond"),
    ("wide_bounds", (ARENA_HEAD + "bounds 0 0 12 1\n").encode(), ":4: key 'bounds': the bounds are 12 m x 1 m"),
    ("wall_outside", (ARENA_HEAD + GOOD_REST + "wall 0.5 0.5 3 0.5\n").encode(), ":7: key 'wall': wall point outside"),
    ("start_in_wall", (ARENA_HEAD + GOOD_REST + "wall 0.5 0.4 0.5 0.6\n").encode(), ":5: key 'start': start inside a wall"),
    ("crossing_walls", (ARENA_HEAD + GOOD_REST + "wall 0.8 0.1 0.8 0.9\n" * 6400).encode(),
     ": key 'wall': 6404 walls whose boxes overlap in 20476804 pairs; the simulator takes at most 20000000"),
    ("long_token", (ARENA_HEAD + "bounds 0 0 1 " + "9" * 100000 + "\n").encode(),
     ":4: key 'bounds': '" + "9" * 32 + "...' is not a finite number"),
]

#: (command, its arguments with ARENA and OUT placeholders)
ARENA_COMMANDS = {
    "evite arenas --check": [sys.executable, "-m", "evite", "arenas", "--check", "ARENA"],
    "evite simulate": [sys.executable, "-m", "evite", "simulate", "--arenas", "ARENA", "--epochs", "1", "--steps", "10",
                       "--out", "OUT"],
    "evite-controller sim": ["BINARY", "sim", "--table", "TABLE", "--arena", "ARENA", "--epochs", "1", "--steps", "10",
                             "--seed", "1", "--save-table", "OUT/t.evtab"],
}

TABLE = str(Path(__file__).resolve().parents[1] / "fuzz" / "corpus" / "trained_3x2.evtab")


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def _out_folder(tmp_path: Path) -> Path:
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("a result from before\n")
    return out


def _check_refusal(r: subprocess.CompletedProcess, code: int, *fragments: str) -> None:
    err = r.stderr.decode("ascii")  # printable ASCII only: no raw bytes reach the terminal
    assert r.returncode == code, err
    assert "Traceback" not in err and err.count("\n") == 1, err
    for f in fragments:
        assert f in err, err


@pytest.mark.parametrize("command", sorted(ARENA_COMMANDS))
@pytest.mark.parametrize("case, content, fragment", _cases(ARENA_CASES))
def test_a_bad_arena_file_is_one_line_naming_the_file_and_key(tmp_path, controller_binary, command, case, content, fragment):
    arena = tmp_path / f"{case}.arena"
    if content is None:
        arena.mkdir()
    else:
        arena.write_bytes(content)
    out = _out_folder(tmp_path)
    before = _snapshot(out)
    args = [a.replace("ARENA", str(arena)).replace("OUT", str(out)).replace("BINARY", controller_binary)
            .replace("TABLE", TABLE) for a in ARENA_COMMANDS[command]]
    r = subprocess.run(args, capture_output=True, timeout=300)
    _check_refusal(r, 2, str(arena), fragment)
    assert _snapshot(out) == before


#: an arena whose walls leave the robot a way out to the edge of its bounds
OPEN_ARENA = ARENA_HEAD + "bounds 0 0 0.6 0.6\nstart 0.1 0.1 0\nwall 0.3 0.1 0.3 0.5\n"


@pytest.mark.slow
def test_an_arena_that_is_not_closed_fails_the_check_with_its_reason(tmp_path):
    arena = tmp_path / "open.arena"
    arena.write_text(OPEN_ARENA)
    r = subprocess.run([sys.executable, "-m", "evite", "arenas", "--check", str(arena)], capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr == ""
    assert r.stdout.startswith("FAIL") and str(arena) in r.stdout and "the arena is not closed" in r.stdout


NOT_CLOSED = ["OPEN: ", "the arena is not closed"]
SCHEDULER = ["--scheduler", "tcp://127.0.0.1:1"]
#: a worker process a core at most: thousands of them never start
ABOVE_CORES = f"--workers 100000 is more than this machine's {os.cpu_count()} cores: give at most {os.cpu_count()}"
#: (case, the arguments of evite before --out, what stderr must hold); OPEN is an open arena file, PHASE1 a folder
#: that looks like a finished phase-1 run
RUN_REFUSALS = [
    ("simulate_open_arena", ["simulate", "--arenas", "OPEN", "--epochs", "1", "--steps", "10"], NOT_CLOSED),
    ("evolve_open_arena", ["evolve", "--arena", "OPEN", "--generations", "1"], NOT_CLOSED),
    ("explore_open_arena", ["explore", "--phase1", "PHASE1", "--methods", "im", "--arenas", "OPEN"], NOT_CLOSED),
    ("reproduce_open_arena", ["reproduce", "--arenas", "OPEN"], NOT_CLOSED),
    ("reproduce_open_phase1_arena", ["reproduce", "--arena", "OPEN"], NOT_CLOSED),
    ("sweep_open_arena", ["sweep", "--param", "phase2.alpha", "--values", "0.5", "--arenas", "OPEN"], NOT_CLOSED),
    ("screen_open_arena", ["screen", "--arenas", "OPEN"], NOT_CLOSED),
    ("evolve_scheduler", ["evolve", *SCHEDULER, "--generations", "1"], ["--scheduler needs --executor dask"]),
    ("reproduce_scheduler", ["reproduce", *SCHEDULER], ["--scheduler needs --executor dask"]),
    ("sweep_scheduler", ["sweep", "--param", "phase2.alpha", "--values", "0.5", *SCHEDULER],
     ["--scheduler needs --executor dask"]),
    ("screen_scheduler", ["screen", *SCHEDULER], ["--scheduler needs --executor dask"]),
    ("reproduce_workers", ["reproduce", "--workers", "0"], ["--workers must be >= 1, got 0"]),
    *[(f"{c}_workers_above_cores", [c, *more, "--workers", "100000"], [ABOVE_CORES])
      for c, more in (("reproduce", []), ("evolve", ["--generations", "1"]), ("screen", []),
                      ("sweep", ["--param", "phase2.alpha", "--values", "0.5"]))],
    ("evolve_resume_without_checkpoint", ["evolve", "--resume", "--generations", "1"], ["OUT/checkpoint.npz: no checkpoint"]),
]


def _fake_phase1(folder: Path) -> Path:
    from evite import params

    folder.mkdir()
    (folder / "config.toml").write_text(params.to_toml(params.Config(), title="phase-1 evolution run"))
    for f in ("archive.npz", "best.npz"):
        (folder / f).write_bytes(b"")
    return folder


@pytest.mark.parametrize("folder", ["existing", "new"])
@pytest.mark.parametrize("case, args, fragments", _cases(RUN_REFUSALS))
def test_a_refused_run_leaves_its_out_folder_as_it_was_or_makes_none(tmp_path, case, args, fragments, folder):
    arena = tmp_path / "open.arena"
    arena.write_text(OPEN_ARENA)
    phase1 = _fake_phase1(tmp_path / "phase1")
    if folder == "existing":
        out = _out_folder(tmp_path)
        before = _snapshot(out)
    else:
        out = tmp_path / "new" / "out"  # neither it nor its parent exists
    fill = {"OPEN": str(arena), "PHASE1": str(phase1), "OUT": str(out)}
    r = subprocess.run([sys.executable, "-m", "evite", *[fill.get(a, a) for a in args], "--out", str(out)],
                       capture_output=True, timeout=120)
    _check_refusal(r, 2, *[f.replace("OPEN", str(arena)).replace("OUT", str(out)) for f in fragments])
    if folder == "existing":
        assert _snapshot(out) == before
    else:
        assert not (tmp_path / "new").exists(), sorted(str(p) for p in (tmp_path / "new").rglob("*"))


def _too_large_table(path: Path) -> Path:
    path.write_bytes(oracle.encode(oracle.blank(_core.Controller.MAX_SENSOR_CLUSTERS + 1, 2, 4, 4)))
    return path


def _corrupt(data: bytes, offset: int) -> bytes:
    b = bytearray(data)
    b[offset] ^= 0xFF
    return bytes(b)


GOOD_TABLE = Path(TABLE).read_bytes()

#: (case, how to make the table file in a folder, what stderr must hold beside the file name)
TABLE_CASES = [
    ("binary", lambda d: (d / "t").write_bytes(os.urandom(3000)) and d / "t", "table refused: table_bad_magic"),
    ("empty", lambda d: (d / "t").write_bytes(b"") or d / "t", "table refused: table_truncated"),
    ("truncated", lambda d: (d / "t").write_bytes(GOOD_TABLE[:-9]) and d / "t", "table refused: table_truncated"),
    ("crc", lambda d: (d / "t").write_bytes(_corrupt(GOOD_TABLE, len(GOOD_TABLE) - 20)) and d / "t", "table refused: table_bad_crc"),
    ("directory", lambda d: d, "is a directory, not a table file"),
    ("missing", lambda d: d / "nowhere.evtab", "cannot read the table file: No such file or directory"),
    ("too_large", lambda d: _too_large_table(d / "big.evtab"),
     "table_too_large: the table needs n_s = 1281 > 1280, this build's capacity"),
]


@pytest.mark.parametrize("command", ["sim", "loop"])
@pytest.mark.parametrize("case, make, fragment", _cases(TABLE_CASES))
def test_a_bad_table_file_is_one_line_naming_the_file_and_reason(tmp_path, controller_binary, command, case, make, fragment):
    src = tmp_path / "tables"
    src.mkdir()
    table = make(src)
    out = _out_folder(tmp_path)
    before = _snapshot(out)
    if command == "sim":
        args = [controller_binary, "sim", "--table", str(table), "--arena", "maze", "--epochs", "1", "--steps", "10",
                "--seed", "1", "--save-table", str(out / "t.evtab")]
    else:
        args = [controller_binary, "loop", "--table", str(table), "--seed", "1"]
    r = subprocess.run(args, input=b"1 2 3 4 5 6 7 8\n", capture_output=True, timeout=60)
    _check_refusal(r, 2, f"evite-controller: {table}: ", fragment)
    assert r.stdout == b""
    assert _snapshot(out) == before


#: (case, stdin, what stderr must hold; every case is on stdin line 2, after one good line)
LOOP_CASES = [
    ("negative", b"1 2 3 4 5 6 7 -5000\n", "'-5000' is outside [0, 4095], the raw IR range"),
    ("huge", b"1 2 3 4 5 6 7 1e38\n", "'1e38' is outside [0, 4095]"),
    ("overflow", b"1 2 3 4 5 6 7 1e39\n", "'1e39' is not a finite number"),
    ("nan", b"nan 2 3 4 5 6 7 8\n", "'nan' is not a finite number"),
    ("word", b"1 2 3 4 five 6 7 8\n", "'five' is not a finite number"),
    ("too_few", b"1 2 3\n", "expected 8 IR values, got 3"),
    ("too_many", b"1 2 3 4 5 6 7 8 9\n", "more than 8 values"),
    ("megabyte_token", b"1 2 3 4 5 6 7 " + b"x" * 1_000_000 + b"\n", "'" + "x" * 40 + "...' is not a finite number"),
    ("binary", b"\x00\xff\x1b[31m\x07 2 3 4 5 6 7 8\n", "'\\x00\\xff\\x1b[31m\\x07' is not a finite number"),
]


@pytest.mark.parametrize("case, line, fragment", _cases(LOOP_CASES))
def test_a_bad_loop_line_is_one_line_naming_the_line_and_the_range(controller_binary, case, line, fragment):
    r = subprocess.run([controller_binary, "loop", "--table", TABLE, "--seed", "1"],
                       input=b"100 100 100 100 100 100 100 100\n" + line, capture_output=True, timeout=60)
    _check_refusal(r, 2, "evite-controller: stdin line 2: ", fragment)
    assert len(r.stderr) < 200
    assert len(r.stdout.splitlines()) == 1  # the good line was answered before the bad one


SIMULATE = ["simulate", "--epochs", "1", "--steps", "50", "--no-progress"]


@pytest.mark.slow
@pytest.mark.parametrize("where", ["folder", "inside"])
def test_simulate_into_an_unwritable_out_is_refused_before_any_work_with_advice_it_takes(tmp_path, where):
    # --out an empty read-only folder, or a folder to make inside one: one line, exit 2, before a step is run
    ro = tmp_path / "ro"
    ro.mkdir()
    with read_only(ro):
        out = ro if where == "folder" else ro / "demo"
        r = subprocess.run([sys.executable, "-m", "evite", *SIMULATE, "--out", str(out)], capture_output=True,
                           timeout=120)
        _check_refusal(r, 2, f"evite simulate: error: {out}: --out cannot be written: Read-only file system (EROFS): "
                             "make it writable, or choose another --out")
        assert b"--resume" not in r.stderr and r.stdout == b""  # no epoch was run, and no flag simulate lacks named
        assert list(ro.iterdir()) == []


def test_a_write_that_fails_in_a_command_without_resume_gives_advice_it_takes(tmp_path, monkeypatch, capsys):
    # the disk fills while simulate writes its results: the one line names the file and no --resume
    def full(tmp, path):
        raise OSError(28, os.strerror(28))

    monkeypatch.setattr(outputs, "_commit", full)
    out = tmp_path / "demo"
    assert main([*SIMULATE, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--resume" not in err, err
    assert err.startswith(f"evite simulate: error: {out}/") and "cannot write it: No space left on device (ENOSPC)" in err
    assert err.endswith("free space or make its folder writable, then run again\n"), err


POOL_ERROR = """
import sys
from evite.executors import ProcessExecutor
from evite.progress import bar


def task(x):
    with bar("a worker's bar", 1, enabled=False):  # a bar made in a worker, as the k-means restarts make them
        pass
    raise ValueError(f"task {x} failed")


if __name__ == "__main__":
    try:
        with ProcessExecutor(workers=2) as pool:
            list(pool.map_unordered(task, range(4)))
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
"""


@pytest.mark.slow
def test_an_error_of_a_pool_run_is_its_one_line_alone(tmp_path):
    # the workers are killed with their pool; nothing they made is left for the resource tracker to warn about
    script = tmp_path / "pool_error.py"
    script.write_text(POOL_ERROR)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 2 and r.stderr.startswith("error: task ") and r.stderr.count("\n") == 1, r.stderr
