"""The run layout: a run file is the run its path and its config name, each run's seed, the arenas' names, the
methods of an arena and the phase-1 runs a reproduction needs (evite.experiment.layout)."""

import hashlib
import json

import numpy as np
import pytest

from evite.experiment.layout import (arena_name, config_sha256, methods_in, phase1_runs, read_run_file,
                                     result_path, run_seed)
from evite.params import Config, from_toml_text
from evite.readback import BadFile

CONFIG = Config()


def _write(path, *, arena="graph", method="im", run=1, seed=None, sha=None, config=CONFIG):
    """A run file holding its identity alone: (arena, method, run), its world seed and its tree's hash (None: the
    config's; False: left out, as files written before the hash was recorded)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    z = {"format": np.array("evite-run-1"), "arena": np.array(arena), "method": np.array(method), "run": np.array(run),
         "seed": np.array(run_seed(config, arena, method, run) if seed is None else seed, np.uint64)}
    if sha is not False:
        z["config_sha256"] = np.array(config_sha256(config) if sha is None else sha)
    np.savez(path, **z)
    return path


def test_a_run_file_is_read_where_its_path_names_its_run(tmp_path):
    path = _write(result_path(tmp_path, "graph", "im", 1))
    z = read_run_file(path, {}, config=CONFIG)
    assert (str(z["arena"]), str(z["method"]), int(z["run"])) == ("graph", "im", 1)
    assert read_run_file(path, {})["seed"] == run_seed(CONFIG, "graph", "im", 1)
    # the same file under the names of other runs, sorting before and after its own
    for arena, method, run in [("graph", "im", 0), ("graph", "im", 2), ("easy", "im", 1), ("maze", "im", 1),
                               ("graph", "evite", 1), ("graph", "random", 1)]:
        other = result_path(tmp_path / f"{arena}-{method}-{run}", arena, method, run)
        other.parent.mkdir(parents=True)
        other.write_bytes(path.read_bytes())
        with pytest.raises(BadFile, match=f"the run file of graph/im/run01, not of {arena}/{method}/run{run:02d}"):
            read_run_file(other, {})


def test_a_run_file_of_another_seed_or_tree_is_refused_and_one_without_the_hash_read(tmp_path):
    path = result_path(tmp_path, "easy", "evite", 3)
    seed = run_seed(CONFIG, "easy", "evite", 3)
    for s in (seed - 1, seed + 1):
        _write(path, arena="easy", method="evite", run=3, seed=s)
        with pytest.raises(BadFile, match=f"its world seed {s} is not this config's"):
            read_run_file(path, {}, config=CONFIG)
        read_run_file(path, {})  # without a config nothing is compared
    sha = config_sha256(CONFIG)
    for other in ("0" * 64, "f" * 64, sha[:-1] + ("0" if sha[-1] != "0" else "1")):
        _write(path, arena="easy", method="evite", run=3, sha=other)
        with pytest.raises(BadFile, match="the tree it records differs"):
            read_run_file(path, {}, config=CONFIG)
    _write(path, arena="easy", method="evite", run=3, sha=False)
    assert "config_sha256" not in read_run_file(path, {}, config=CONFIG)
    # another tree of the same seed: its own file is read, this one's refused
    other = CONFIG.with_values({"experiment.epochs": CONFIG.experiment.epochs + 1})
    assert config_sha256(other) != sha
    _write(path, arena="easy", method="evite", run=3, config=other)
    read_run_file(path, {}, config=other)
    with pytest.raises(BadFile, match="the tree it records differs"):
        read_run_file(path, {}, config=CONFIG)


def test_read_run_file_takes_its_config_by_keyword_only(tmp_path):
    path = _write(result_path(tmp_path, "graph", "im", 1))
    with pytest.raises(TypeError):
        read_run_file(path, {}, CONFIG)
    with pytest.raises(FileNotFoundError, match="no such run file"):
        read_run_file(tmp_path / "runs/graph/im/run09.npz", {})


def test_the_config_hash_is_that_of_its_identity_with_the_keys_sorted():
    identity = CONFIG.identity()
    assert list(identity) != sorted(identity)  # declared in another order than the alphabet's
    canonical = json.dumps(dict(sorted(identity.items())))
    assert config_sha256(CONFIG) == hashlib.sha256(canonical.encode()).hexdigest()


def test_run_seeds_are_pinned():
    # every run of a reproduction is seeded so: a change here changes every recorded run
    assert run_seed(CONFIG, "easy", "evite", 0) == 4032696121692193469
    assert run_seed(CONFIG, "graph", "im", 3) == 4360922482051365598
    assert run_seed(CONFIG.with_values({"seed": 12345}), "maze", "random", 14) == 2554173453455438826
    # the arena and the method are kept apart in the key: moving a letter from one to the other is another seed
    assert run_seed(CONFIG, "ab", "c", 0) != run_seed(CONFIG, "a", "bc", 0)
    assert all(0 <= run_seed(CONFIG, "easy", m, r) < 2**63 for m in ("im", "evite") for r in range(20))


def test_an_arena_is_named_by_its_name_or_its_files_stem():
    assert arena_name("easy") == "easy"
    assert arena_name("arenas/maze.arena") == "maze"
    assert arena_name("/tmp/x/my room.arena") == "my room"
    assert arena_name("notes.txt") == "notes.txt"


def test_evite_local_runs_in_every_arena_but_the_one_phase_1_ran_in():
    config = CONFIG.with_values({"phase1.arena": "graph"})
    assert "evite_local" not in methods_in(config, "graph")
    assert "evite_local" not in methods_in(config, "arenas/graph.arena")
    for arena in ("easy", "maze", "arenas/easy.arena", "aaa", "zzz"):  # names before and after graph
        assert methods_in(config, arena) == CONFIG.experiment.methods
    without = config.with_values({"experiment.methods": ("im", "evite")})
    assert methods_in(without, "graph") == ("im", "evite")


@pytest.mark.parametrize("phase1_arena", ["easy", "graph", "maze"])
def test_phase_1_runs_on_its_arena_and_for_evite_local_on_every_other(tmp_path, phase1_arena):
    # the value read from a file, as a reproduction's config.toml gives it
    shared = from_toml_text(f'[phase1]\narena = "{phase1_arena}"\n[experiment]\nphase1_runs = "shared"\n')
    assert shared.experiment.phase1_runs == "shared"
    runs = phase1_runs(shared, tmp_path)
    assert sorted(runs) == [("easy", None), ("graph", None), ("maze", None)]
    for (arena, _), (folder, c) in runs.items():
        assert folder == tmp_path / "phase1" / arena and c.phase1.arena == arena
    per_run = shared.with_values({"experiment.phase1_runs": "per_run", "experiment.runs": 2})
    runs = phase1_runs(per_run, tmp_path)
    assert sorted(runs) == sorted((a, r) for a in ("easy", "graph", "maze") for r in range(2))
    # without evite_local, phase 1 runs on its own arena alone
    alone = shared.with_values({"experiment.methods": ("im", "evite")})
    assert sorted(phase1_runs(alone, tmp_path)) == [(phase1_arena, None)]
