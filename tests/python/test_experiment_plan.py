"""What a reproduction refuses before it writes anything, and the tasks it plans (evite.experiment.plan), in the
fast suite: every folder here is made by hand, no phase 1 runs. (test_experiment_reproduce runs a reproduction.)"""

import pytest

from evite import params
from evite.experiment.layout import phase1_runs
from evite.experiment.plan import check_config, check_reproduction, tasks
from evite.outputs import LOCK_NAME
from evite.params import read_toml, to_toml


@pytest.fixture
def config():
    return params.preset("quick")


def _check(config, out, tmp_path, resume):
    return check_reproduction(config, out, resume=resume, phase1_root=tmp_path / "p1")


def test_an_empty_folder_plans_every_phase_1_none_finished(config, tmp_path):
    p1, finished = _check(config, tmp_path / "out", tmp_path, resume=False)
    assert p1 == phase1_runs(config, tmp_path / "p1") and len(p1) == 5
    assert finished == set()


def test_a_folder_that_holds_a_reproduction_needs_resume(config, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "config.toml").write_text(to_toml(config))
    with pytest.raises(ValueError, match="already holds a reproduction: add --resume"):
        _check(config, out, tmp_path, resume=False)
    p1, _ = _check(config, out, tmp_path, resume=True)  # the same config resumes
    assert p1 == phase1_runs(config, tmp_path / "p1")


def test_a_resumed_folder_of_another_config_is_refused_naming_the_fields(config, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "config.toml").write_text(to_toml(config.with_values({"seed": 7})))
    with pytest.raises(ValueError, match=r"has another config \(fields seed\)"):
        _check(config, out, tmp_path, resume=True)


def test_a_resumed_folder_without_config_must_hold_a_reproductions_runs_or_phase1(config, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK_NAME).write_text("")
    _check(config, out, tmp_path, resume=True)  # the lock alone: nothing was written yet
    for stray in ("notes.txt", ".DS_Store"):  # names after the lock's and before it
        (out / stray).write_text("mine")
        with pytest.raises(ValueError, match="--resume but no config.toml there, nor a reproduction's runs/ or phase1/"):
            _check(config, out, tmp_path, resume=True)
        _check(config, out, tmp_path, resume=False)  # not resumed: a folder of other files is written into
        (out / stray).unlink()
    (out / "notes.txt").write_text("mine")
    for sub in ("runs", "phase1"):
        (out / sub).mkdir()
        _check(config, out, tmp_path, resume=True)
        (out / sub).rmdir()


def test_resume_and_the_phase_1_root_are_named_arguments(config, tmp_path):
    with pytest.raises(TypeError):
        check_reproduction(config, tmp_path / "out", True, tmp_path / "p1")


def test_an_arena_not_found_is_refused_naming_it(config, tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere-arena"):
        check_config(config.with_values({"experiment.arenas": ("easy", "nowhere-arena")}))
    with pytest.raises(FileNotFoundError, match="nowhere-arena"):
        _check(config.with_values({"phase1.arena": "nowhere-arena"}), tmp_path / "out", tmp_path, resume=False)


def test_a_shared_phase_1_read_from_a_file_plans_one_per_arena_and_names_the_references(config, tmp_path):
    # a tree read from a file holds strings made as it is parsed, not the literals of the code
    f = tmp_path / "c.toml"
    f.write_text(to_toml(config.with_values({"experiment.phase1_runs": "shared"})))
    shared = read_toml(f)
    p1 = phase1_runs(shared, tmp_path)
    disc = {key: tmp_path / f"disc-{key[0]}.npz" for key in p1}
    items = tasks(shared, tmp_path, p1, disc, references=tmp_path / "refs")
    assert {t["phase1"] for t in items} == {str(tmp_path / "phase1" / "easy")}
    assert {t["references"] for t in items} == {str(tmp_path / "refs")}
    assert {t["references"] for t in tasks(shared, tmp_path, p1, disc)} == {None}
