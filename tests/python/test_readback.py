"""Every file the tools read back from their own folders is checked, and a bad one is named (evite.readback).

Each case damages one file of a finished small reproduction (or of an explore folder made from it), cut short,
overwritten with garbage or changed in one way, and runs the command that reads it back: the refusal is one line
that names the file, says what is wrong and what to do, with exit status 2 and no word of numpy's or pickle's; a
damaged cache (the discretisation) is computed again instead, with one line that says so. Following the advice a
refusal gives (remove the file, resume) ends with the results of the undamaged folder, byte for byte.
"""

import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

from evite.cli import main
from evite.readback import Array, BadFile, check_format, quoted, read_npz

#: what must never reach the user: numpy's and zipfile's own words
BARE = ("allow_pickle", "pickled (object) data", "BadZipFile", "zipfile", "Traceback", "np.load")


# ---------------------------------------------------------------- the module's own checks


def test_a_format_of_a_newer_version_is_refused_naming_both_versions(tmp_path):
    check_format(tmp_path, "evite-run-1", "evite-run-1", kind="a run file", todo="remove it")
    with pytest.raises(BadFile, match=r"written in format evite-run-2, newer than this evite reads \(evite-run-1\); "
                                      r"read it with the evite that wrote it"):
        check_format(tmp_path / "f", "evite-run-2", "evite-run-1", kind="a run file", todo="remove it")
    with pytest.raises(BadFile, match=r"older than this evite reads \(evite-run-1\); remove it$"):
        check_format(tmp_path / "f", "evite-run-0", "evite-run-1", kind="a run file", todo="remove it")
    with pytest.raises(BadFile, match=r"not a run file: its format is 'evite-archive-1', expected evite-run-1"):
        check_format(tmp_path / "f", "evite-archive-1", "evite-run-1", kind="a run file", todo="remove it")


def test_quoted_escapes_what_is_not_printable_and_cuts_long_text():
    assert quoted("ab\x00\x1b[31m\u00e9\u4e00") == "'ab\\x00\\x1b[31m\\xe9\\u4e00'"
    assert quoted("x" * 100, limit=5) == "'xxxxx...'"


def test_read_npz_checks_each_key_dtype_and_shape_and_names_the_sizes_shared_by_keys(tmp_path):
    f = tmp_path / "f.npz"
    np.savez(f, a=np.zeros((3, 8), np.float32), b=np.zeros(3, np.int64), s=np.array("x"))
    keys = {"a": Array("float32", ("n", 8)), "b": Array("int", ("n",)), "s": Array("text")}
    got = read_npz(f, keys, kind="a test file", todo="remove it")
    assert sorted(got.files) == ["a", "b", "s"] and got["a"].shape == (3, 8)
    with pytest.raises(BadFile, match=r"key 'a' has shape \(3, 8\), expected \(4, 8\)"):
        read_npz(f, keys, kind="a test file", todo="remove it", sizes={"n": 4})
    np.savez(f, a=np.zeros((3, 8), np.float32), b=np.zeros(2, np.int64), s=np.array("x"))
    with pytest.raises(BadFile, match=r"key 'b' has shape \(2,\), expected \(3,\)"):
        read_npz(f, keys, kind="a test file", todo="remove it")
    np.savez(f, a=np.zeros((3, 8)), b=np.zeros(3, np.int64), s=np.array("x"))
    with pytest.raises(BadFile, match=r"key 'a' holds float64 values, expected float32"):
        read_npz(f, keys, kind="a test file", todo="remove it")
    np.savez(f, a=np.zeros((3, 8), np.float32))
    with pytest.raises(BadFile, match=r"not a test file: key\(s\) b, s missing; remove it$"):
        read_npz(f, keys, kind="a test file", todo="remove it")
    assert read_npz(f, keys, kind="a test file", todo="remove it", optional=("b", "s")).files == ["a"]


def test_the_package_loads_npz_files_in_one_place_and_never_with_pickle():
    import ast

    import evite

    calls = []
    for f in sorted(Path(evite.__file__).parent.rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "load"
                    and isinstance(node.func.value, ast.Name) and node.func.value.id in ("np", "numpy")):
                pickle = [k.value for k in node.keywords if k.arg == "allow_pickle"]
                calls.append((f.name, [isinstance(v, ast.Constant) and v.value is False for v in pickle]))
    assert calls == [("readback.py", [True])]


# ---------------------------------------------------------------- the folders' files, damaged


def _cut(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _cut_at_line(path: Path) -> None:
    """Half the bytes, back to the last line's end: a text file cut short between two lines (a cut inside a line
    is the garbage case's, a file that does not parse)."""
    data = path.read_bytes()
    path.write_bytes(data[: data.rfind(b"\n", 0, len(data) // 2) + 1])


def _cut_lines(path: Path) -> None:
    """The first half of the lines: a text file cut short that still parses."""
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[: len(lines) // 2]))


def _garbage(path: Path) -> None:
    path.write_bytes(np.random.default_rng(len(path.name)).bytes(max(path.stat().st_size, 64)))


def _empty(path: Path) -> None:
    path.write_bytes(b"")


def _flip(path: Path) -> None:
    """One byte of the middle of the largest member's data changed: the zip directory is whole, the member's CRC
    fails (a byte of the middle of the file may fall in a member's local header, whose date no reader checks)."""
    import struct
    import zipfile

    data = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as z:
        info = max(z.infolist(), key=lambda i: i.compress_size)
    name_len, extra_len = struct.unpack("<HH", data[info.header_offset + 26:info.header_offset + 30])
    data[info.header_offset + 30 + name_len + extra_len + info.compress_size // 2] ^= 0xFF
    path.write_bytes(bytes(data))


def _npz(**changes):
    """A rewrite of an .npz with keys changed (None removes one)."""

    def change(path: Path) -> None:
        with np.load(path) as z:
            arrays = {k: z[k] for k in z.files}
        for k, v in changes.items():
            arrays.pop(k) if v is None else arrays.__setitem__(k, v(arrays[k]) if callable(v) else v)
        np.savez(path, **arrays)

    return change


def _text(old: str, new: str):
    def change(path: Path) -> None:
        text = path.read_text()
        assert old in text
        path.write_text(text.replace(old, new, 1))

    return change


def _unfinished(damage):
    """The damage done to a checkpoint of a phase 1 killed before its archive: resuming reads the checkpoint."""

    def change(path: Path) -> None:
        (path.parent / "archive.npz").unlink()
        damage(path)

    return change


RUN = "runs/easy/im/run00.npz"
P1 = "phase1/easy"
#: (case, the file damaged, the damage, what stderr says after the file's name)
CASES = [
    ("run_cut", RUN, _cut, "not a run file: a damaged .npz file (cut short, or overwritten); remove it and resume"),
    ("run_garbage", RUN, _garbage, "not a run file: not an .npz file (garbage, or another kind of file); remove it"),
    ("run_empty", RUN, _empty, "an empty file, not a run file; remove it and resume"),
    ("run_crc", RUN, _flip, "fails its CRC check: the file is damaged; remove it"),
    ("run_pickled", RUN, _npz(modes=np.array([None, 1], dtype=object)), "key 'modes' holds pickled objects, which "
                                                                          "evite never reads"),
    ("run_newer", RUN, _npz(format=np.array("evite-run-2")), "written in format evite-run-2, newer than this evite "
                                                            "reads (evite-run-1); read it with the evite that wrote it"),
    ("run_not_ours", RUN, _npz(format=np.array("something-else")), "not a run file: its format is 'something-else', "
                                                                   "expected evite-run-1"),
    ("run_dtype", RUN, _npz(p1=lambda a: a.astype(float)), "key 'p1' holds float64 values, expected int"),
    ("run_shape", RUN, _npz(p1=lambda a: a[:2]), "key 'p1' has shape (2,), expected (3,)"),
    ("run_key", RUN, _npz(collisions=None), "not a run file: key(s) collisions missing"),
    ("run_other_run", RUN, _npz(method=np.array("evite")), "the run file of easy/evite/run00, not of easy/im/run00"),
    ("run_other_config", RUN, _npz(config_sha256=np.array("0" * 64)),
     "a run of another config than the folder's config.toml (or the options given): the tree it records differs"),
    ("run_other_seed", RUN, _npz(seed=np.array(1, np.uint64)), "its world seed 1 is not this config's"),
    ("checkpoint_cut", f"{P1}/checkpoint.npz", _unfinished(_cut), "not an evite evolution checkpoint: a damaged .npz "
                                                                  "file"),
    ("checkpoint_garbage", f"{P1}/checkpoint.npz", _unfinished(_garbage), "not an evite evolution checkpoint: not an "
                                                                          ".npz file"),
    ("checkpoint_newer", f"{P1}/checkpoint.npz", _unfinished(_npz(format=np.array("evite-evolution-checkpoint-2"))),
     "written in format evite-evolution-checkpoint-2, newer than this evite reads (evite-evolution-checkpoint-1)"),
    ("checkpoint_log", f"{P1}/checkpoint.npz", _unfinished(_npz(log=lambda a: a[:1])),
     "records 2 generations done but its log has 1 rows"),
    ("checkpoint_state", f"{P1}/checkpoint.npz", _unfinished(_npz(strategy_parents=lambda a: a[:, :5])),
     "key 'strategy_parents' has shape (2, 5), expected (n, 112)"),
    ("best_cut", f"{P1}/best.npz", _cut, "not a best-genomes file: a damaged .npz file"),
    ("best_garbage", f"{P1}/best.npz", _garbage, "not a best-genomes file: not an .npz file"),
    ("best_other_run", f"{P1}/best.npz", _npz(genomes=lambda a: a + np.float32(1)),
     "phase1/easy/archive.npz re-ran; remove it and resume (--resume re-runs the archive from checkpoint.npz)"),
    ("archive_cut", f"{P1}/archive.npz", _cut, "not an evite archive: a damaged .npz file"),
    ("archive_garbage", f"{P1}/archive.npz", _garbage, "not an evite archive: not an .npz file"),
    ("archive_newer", f"{P1}/archive.npz", _npz(format=np.array("evite-archive-2")),
     "written in format evite-archive-2, newer than this evite reads (evite-archive-1)"),
    ("archive_other_config", f"{P1}/archive.npz", _npz(eps=np.array([300.0, 150.0])),
     "the archive of another phase 1: it records clusters.eps_sensor = 300.0, the config has 450.0"),
    ("archive_shape", f"{P1}/archive.npz", _npz(motors=lambda a: a[..., :1]),
     "key 'motors' has shape (2, 1, 200, 1), expected (2, 1, 200, 2)"),
    ("config_empty", "config.toml", _empty, "an empty file, not a config; remove it and resume with the run's own "
                                            "options"),
    ("config_cut", "config.toml", _cut_at_line, "lists no "),
    ("config_garbage", "config.toml", _garbage, "not a config: byte 0x"),
    ("config_not_ours", "config.toml", _text("# evite-config-1: reproduction", "# my notes"),
     "not a config evite wrote: its first line is '# my notes', not '# evite-config-1: ...'"),
    ("config_newer", "config.toml", _text("# evite-config-1", "# evite-config-2"),
     "written in format evite-config-2, newer than this evite reads (evite-config-1)"),
    ("config_bad_value", "config.toml", _text("lam = 40", "lam = -4"), "config field 'phase2.lam' must be"),
    ("phase1_config_cut", f"{P1}/config.toml", _cut, "lists no arena_sha256 in its [run] facts: cut short"),
    ("phase1_config_arena", f"{P1}/config.toml", _text("arena_sha256 = \"", "arena_sha256 = \"0"),
     "phase 1 ran on another version of arena 'easy'; restore the arena file it ran on"),
    ("phase1_config_garbage", f"{P1}/config.toml", _garbage, "not a config: byte 0x"),
    ("lock_folder", ".evite.lock", lambda p: (p.unlink(), p.mkdir()), "a folder, not a lock file; remove it"),
]


@pytest.fixture
def folder(small_reproduction, tmp_path) -> Path:
    """A copy of the small reproduction, and its config beside it (the options it was run with)."""
    out = tmp_path / "repro"
    shutil.copytree(small_reproduction, out)
    shutil.copy(out / "config.toml", tmp_path / "options.toml")
    return out


def _resume(folder: Path, capsys) -> tuple[int, str]:
    capsys.readouterr()
    status = main(["reproduce", "--config", str(folder.parent / "options.toml"), "--out", str(folder), "--resume",
                   "--executor", "local", "--no-progress"])
    return status, capsys.readouterr().err


def _check_refusal(status: int, err: str, path: Path, fragment: str) -> None:
    assert status == 2, err
    assert err.count("\n") == 1 and err.startswith(f"evite reproduce: error: {path}: "), err
    assert fragment in err, err
    assert not any(word in err for word in BARE), err


#: the cases make check runs too (make test runs them all)
SAMPLE = {"run_garbage", "config_bad_value"}


@pytest.mark.parametrize("case, name, damage, fragment",
                         [pytest.param(*c, id=c[0], marks=() if c[0] in SAMPLE else pytest.mark.slow) for c in CASES])
def test_a_damaged_file_is_refused_in_one_line_naming_it_what_is_wrong_and_what_to_do(folder, capsys, case, name,
                                                                                     damage, fragment):
    path = folder / name
    damage(path)
    before = path.read_bytes() if path.is_file() else None
    status, err = _resume(folder, capsys)
    _check_refusal(status, err, path, fragment)
    assert (path.read_bytes() if path.is_file() else None) == before  # named, not removed or rewritten


#: the cases whose advice is "remove it and resume": following it gives the undamaged folder's results
FOLLOWED = ["run_garbage", "run_other_config", "checkpoint_cut", "best_cut", "archive_garbage", "config_empty",
            "config_cut", "phase1_config_garbage"]


def _results(folder: Path) -> dict:
    files = ["table1.csv", "stats.md", *sorted(str(p.relative_to(folder)) for p in (folder / "runs").rglob("*.npz"))]
    return {f: (folder / f).read_bytes() for f in files}


@pytest.mark.slow
@pytest.mark.parametrize("case", FOLLOWED)
def test_removing_the_named_file_and_resuming_gives_the_undamaged_results(small_reproduction, folder, capsys, case):
    _, name, damage, _ = next(c for c in CASES if c[0] == case)
    damage(folder / name)
    status, err = _resume(folder, capsys)
    assert status == 2 and "remove it" in err, err
    (folder / name).unlink()
    status, err = _resume(folder, capsys)
    assert status == 0, err
    assert _results(folder) == _results(small_reproduction)


@pytest.mark.slow
@pytest.mark.parametrize("damage", [_cut, _garbage, _flip, _npz(n_s=np.array(7)), _npz(eps_sensor=np.array(1.0)),
                                    _npz(sensor_centres=lambda a: a[:, :3])],
                         ids=["cut", "garbage", "crc", "counts", "other_config", "shape"])
def test_a_damaged_discretisation_is_computed_again_saying_so(small_reproduction, folder, capsys, damage):
    from evite.phase2.discretise import discretisation_path
    from evite.params import read_toml

    path = discretisation_path(folder / P1, read_toml(folder / "config.toml"))  # the one the reproduction reads
    damage(path)
    status, err = _resume(folder, capsys)
    assert status == 0, err
    assert err.count("\n") == 1 and err.startswith(f"evite: {path}: ") and "it is a cache: computing it again" in err
    assert not any(word in err for word in BARE), err
    assert path.read_bytes() == (small_reproduction / path.relative_to(folder)).read_bytes()
    assert _results(folder) == _results(small_reproduction)


# ---------------------------------------------------------------- the other readers


@pytest.mark.slow
@pytest.mark.parametrize("command", [["report", "DIR"], ["replay", "DIR", "--out", "PAGE", "--no-progress"]])
@pytest.mark.parametrize("damage", [_cut, _garbage], ids=["cut", "garbage"])
def test_report_and_replay_name_a_damaged_run_file(folder, capsys, command, damage):
    damage(folder / RUN)
    capsys.readouterr()
    fill = {"DIR": str(folder), "PAGE": str(folder.parent / "p.html")}
    assert main([fill.get(a, a) for a in command]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f": error: {folder / RUN}: not a run file: " in err, err
    assert not any(word in err for word in BARE), err


def _newer_table(path: Path) -> None:
    """Version 3, the CRC made good again: a table file of a newer format."""
    data = bytearray(path.read_bytes())
    struct.pack_into("<I", data, 8, 3)
    struct.pack_into("<I", data, len(data) - 4, zlib.crc32(bytes(data[:-4])))
    path.write_bytes(bytes(data))


@pytest.fixture(scope="module")
def explore_folder(small_reproduction, tmp_path_factory) -> Path:
    # from a copy of the phase 1: explore caches its discretisation beside it
    where = tmp_path_factory.mktemp("explore")
    phase1 = shutil.copytree(small_reproduction / P1, where / "phase1")
    out = where / "ex"
    assert main(["explore", "--methods", "im", "--arenas", "easy", "--phase1", str(phase1), "--epochs", "2", "--steps",
                 "100", "--restarts", "1", "--lam", "40", "--mu", "10", "--out", str(out), "--no-progress"]) == 0
    return out


#: (case, the file of an explore folder damaged, the damage, what stderr says after its name)
EXPLORE_CASES = [
    ("table_cut", "tables-initial.evtab", _cut, "table: table_truncated; run the explore again (evite explore --config"),
    ("table_garbage", "tables-initial.evtab", _garbage, "table: table_bad_magic; run the explore again"),
    ("table_newer", "tables-initial.evtab", _newer_table, "table: table_bad_version: the file is format version 3, "
                                                          "newer than this build reads (versions 1 to 2)"),
    ("epochs_garbage", "epochs.csv", _garbage, "not an explore run's epochs.csv"),
    ("explore_config_empty", "config.toml", _empty, "an empty file, not a config; run the explore again"),
    ("explore_config_garbage", "config.toml", _garbage, "not a config: byte 0x"),
    ("explore_config_cut", "config.toml", _cut_lines, "lists no phase1_dir in its [run] facts: cut short"),
    ("epochs_cut", "epochs.csv", _cut_lines, "records 0 epochs of the run's 2: cut short"),
]


@pytest.mark.slow
@pytest.mark.parametrize("case, name, damage, fragment", EXPLORE_CASES, ids=[c[0] for c in EXPLORE_CASES])
def test_replay_names_a_damaged_file_of_an_explore_folder(explore_folder, tmp_path, capsys, case, name, damage,
                                                          fragment):
    folder = tmp_path / "ex"
    shutil.copytree(explore_folder, folder)
    damage(folder / name)
    capsys.readouterr()
    assert main(["replay", str(folder), "--out", str(tmp_path / "p.html"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"evite replay: error: {folder / name}: ") and fragment in err, err
    assert not any(word in err for word in BARE), err


def test_a_table_file_of_a_newer_format_is_refused_by_the_binary_naming_both_versions(small_reproduction, tmp_path,
                                                                                     controller_binary):
    table = tmp_path / "t.evtab"
    shutil.copy(small_reproduction / "runs" / "easy" / "im" / "run00.evtab", table)
    _newer_table(table)
    r = subprocess.run([controller_binary, "sim", "--table", str(table), "--arena", "easy", "--epochs", "1", "--steps",
                        "10", "--seed", "1"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert r.stderr == (f"evite-controller: {table}: table refused: table_bad_version: the file is format version 3, "
                        "newer than this build reads (versions 1 to 2)\n")


# ---------------------------------------------------------------- lock files

_HOLD_WITH = """
import fcntl, os, sys, time
fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT, 0o644)
fcntl.flock(fd, fcntl.LOCK_EX)
os.ftruncate(fd, 0)
os.write(fd, bytes.fromhex(sys.argv[2]))
print("locked", flush=True)
time.sleep(600)
"""


@pytest.mark.slow
def test_a_held_lock_whose_record_is_garbage_is_named_with_its_bytes_escaped(folder, capsys):
    holder = subprocess.Popen([sys.executable, "-c", _HOLD_WITH, str(folder / ".evite.lock"),
                               (b"\x00\xff\x1b[31m" + b"x" * 300).hex()], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        status, err = _resume(folder, capsys)
        assert status == 2
        assert err == (f"evite reproduce: error: {folder}: in use by another process (its lock file records "
                       f"'\\x00\\ufffd\\x1b[31m{'x' * 33}...'); wait for it to end or choose another folder\n")
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()


@pytest.mark.slow
@pytest.mark.parametrize("damage, said", [(_cut, True), (_garbage, True), (_empty, False)],
                         ids=["cut", "garbage", "empty"])
def test_a_lock_nobody_holds_is_taken_over_whatever_it_records_saying_so(small_reproduction, folder, capsys, damage,
                                                                          said):
    lock = folder / ".evite.lock"
    damage(lock)
    status, err = _resume(folder, capsys)
    assert status == 0, err
    if said:
        assert err.count("\n") == 1 and err.startswith(f"evite: {lock}: records no holder evite wrote ('"), err
        assert err.endswith("'); nobody holds it: taking it over\n"), err
    else:  # an empty lock is a holder killed before it wrote its record: nothing to say
        assert err == ""
    assert lock.read_text() == f"evite reproduce (pid {os.getpid()} on host {socket.gethostname()})\n"
    assert _results(folder) == _results(small_reproduction)
