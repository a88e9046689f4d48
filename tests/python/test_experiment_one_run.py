"""Where a reference run is shared and what its key is a function of (evite.experiment.one_run), in the fast suite:
the key changes with everything a reference run depends on and with nothing else, so readings that agree on the
world share the run and no others do. (test_experiment_reproduce shares them in a reproduction.)"""

import re
import shutil

import numpy as np
import pytest

from evite import arenas, params
from evite.experiment import one_run
from evite.experiment.layout import result_path
from evite.experiment.one_run import reference_key, reference_path, run_one
from evite.params import read_toml
from evite.phase2.discretise import discretisation_path


@pytest.fixture
def config():
    return params.preset("quick")


def test_a_reference_run_is_shared_under_its_arena_and_method_named_by_its_run_and_key(config, tmp_path):
    path = reference_path(tmp_path / "refs", config, "easy", "random", 3)
    assert path.parent == tmp_path / "refs" / "easy" / "random"
    assert re.fullmatch(r"run03-[0-9a-f]{16}\.npz", path.name)
    assert path.name == f"run03-{reference_key(config, 'easy', 'random', 3)[:16]}.npz"
    # an arena given by its file is named by the file's stem
    f = tmp_path / "mine.arena"
    shutil.copy(arenas.arena_path("easy"), f)
    assert reference_path(tmp_path, config, str(f), "braitenberg", 12).parent == tmp_path / "mine" / "braitenberg"
    assert reference_path(tmp_path, config, str(f), "braitenberg", 12).name.startswith("run12-")


def test_the_key_changes_with_what_a_reference_run_depends_on_and_nothing_else(config, tmp_path):
    key = reference_key(config, "easy", "random", 0)
    assert re.fullmatch(r"[0-9a-f]{64}", key) and reference_key(config, "easy", "random", 0) == key
    changed = {
        "the method": reference_key(config, "easy", "braitenberg", 0),
        "the run": reference_key(config, "easy", "random", 1),
        "the arena": reference_key(config, "graph", "random", 0),
        "the seed": reference_key(config.with_values({"seed": 1}), "easy", "random", 0),
        "the epochs": reference_key(config.with_values({"experiment.epochs": 61}), "easy", "random", 0),
        "the steps": reference_key(config.with_values({"sim.steps": 2001}), "easy", "random", 0),
        "the snapshot": reference_key(config.with_values({"experiment.snapshot_epoch": 5}), "easy", "random", 0),
        "a world option": reference_key(config.with_values({"sim.motor_noise": 0.06}), "easy", "random", 0),
    }
    for what, other in changed.items():
        assert other != key, what
    # the arena's bytes, not where its file lies: a copy elsewhere (of the same name) gives the same key, other bytes another
    f = tmp_path / "easy.arena"
    shutil.copy(arenas.arena_path("easy"), f)
    assert reference_key(config, str(f), "random", 0) == key
    f.write_bytes(f.read_bytes() + b"\n")
    assert reference_key(config, str(f), "random", 0) != key
    # what only phase 1 or the learning methods read is not in it
    for field, value in {"phase2.alpha": 0.5, "phase1.generations": 3, "experiment.runs": 2}.items():
        assert reference_key(config.with_values({field: value}), "easy", "random", 0) == key, field


@pytest.fixture(scope="module")
def small(small_reproduction):
    """The small reproduction's config (2 epochs of 40 steps) and phase 1, for tasks of run_one."""
    config = read_toml(small_reproduction / "config.toml").with_values({"experiment.epochs": 2, "sim.steps": 40})
    return config, small_reproduction / "phase1" / "easy"


def _task(small, out, method, run, references=None):
    config, d = small
    config = config.with_values({"experiment.methods": tuple(dict.fromkeys(("im", method)))})
    return {"out": str(out), "phase1": str(d), "config": config.to_dict(), "arena": "easy", "method": method,
            "run": run, "discretisation": str(discretisation_path(d, config)),
            "references": str(references) if references is not None else None}


def test_only_the_first_run_of_a_learning_method_keeps_its_tables(small, tmp_path):
    for run in (0, 1):
        run_one(_task(small, tmp_path, "im", run))
    assert result_path(tmp_path, "easy", "im", 0).with_suffix(".evtab").is_file()
    assert not result_path(tmp_path, "easy", "im", 1).with_suffix(".evtab").exists()
    assert result_path(tmp_path, "easy", "im", 1).is_file()


def test_a_reference_run_is_written_once_to_the_shared_folder_and_read_from_it_after(small, tmp_path, monkeypatch):
    refs = tmp_path / "refs" / "deep"  # made with its parents, and shared by two runs of one method
    for run in (0, 1):
        run_one(_task(small, tmp_path / "a", "random", run, refs))
        assert reference_path(refs, small[0].with_values({"experiment.methods": ("im", "random")}), "easy", "random",
                              run).is_file()

    def no_run(*args, **kwargs):
        raise AssertionError("a shared reference run ran again")

    monkeypatch.setattr(one_run, "run_controller", no_run)
    for run in (0, 1):
        run_one(_task(small, tmp_path / "b", "random", run, refs))
        with np.load(result_path(tmp_path / "a", "easy", "random", run)) as a, \
                np.load(result_path(tmp_path / "b", "easy", "random", run)) as b:
            assert set(a.files) == set(b.files)
            for k in a.files:
                np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.mark.parametrize("method, shape", [("wrong_space", "(3, 2)"), ("wide_space", None)])
def test_a_controller_whose_decisions_are_not_the_runs_clusters_is_refused_naming_the_method(small, tmp_path, method,
                                                                                              shape):
    with pytest.raises(ValueError, match=rf"method 'plugin_methods:{method}': its controller's decision_space\(\) is "
                                         rf"{re.escape(shape) if shape else '.*'}, not the discretisation's"):
        run_one(_task(small, tmp_path, f"plugin_methods:{method}", 0))
    assert not result_path(tmp_path, "easy", f"plugin_methods:{method}", 0).exists()
