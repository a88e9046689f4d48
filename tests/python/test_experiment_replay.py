"""evite replay: runs rebuilt from their folders, checked against their records, and refused when their files changed."""

import shutil
import subprocess

import numpy as np
import pytest

from evite import _core, arenas
from evite.cli import main
from evite.experiment.replay import build_controller, replay, sources_of
from evite.viewer.page import page_data


def test_every_epoch_of_every_method_replays_as_its_run_file_recorded(small_reproduction):
    sources = sources_of(small_reproduction)
    assert [s.method for s in sources] == ["curiosity", "im", "evite"]
    for s in sources:
        with np.load(s.record) as z:
            for e in range(3):
                r = replay(s, e)
                assert (r.p1, r.p2, r.collisions) == (z["p1"][e], z["p2"][e], z["collisions"][e])
                assert r.poses.shape == (200, 3) and r.so_far[-1].tolist() == [r.p1, r.p2, r.collisions]
                assert (r.q_rows is not None) == (s.method != "curiosity")


def test_the_replayed_epoch_is_that_epoch_of_the_whole_run_recorded(small_reproduction):
    s = sources_of(small_reproduction, methods=["evite"])[0]
    r = replay(s, 2)
    whole = _core.simulate(arenas.load(s.arena), build_controller(s), epochs=3, steps=s.steps, seed=s.seed,
                           record=True, **s.world)
    for mine, theirs in ((r.poses, "poses"), (r.sensors, "sensors"), (r.motors, "motors"), (r.decisions, "decision_steps"),
                         (r.q_rows, "q_rows"), (r.stay_rows, "stay_rows"), (r.so_far, "so_far")):
        assert (mine == whole[theirs][2]).all(), theirs
    # the map under the page is the run's visits before the epoch: the whole run's less the epoch's own
    first_two = _core.simulate(arenas.load(s.arena), build_controller(s), epochs=2, steps=s.steps, seed=s.seed, **s.world)
    assert (r.visits == first_two["cumulative"]).all() and r.visits.sum() > 0
    assert (replay(s, 0).visits == 0).all()


def test_reproduce_writes_one_page_per_arena_of_every_method_at_the_last_epoch(small_reproduction):
    data = page_data((small_reproduction / "replay-easy.html").read_text())
    assert [p["label"] for p in data["panels"]] == ["Curiosity", "IM", "EvITE"]
    assert {p["epoch"] for p in data["panels"]} == {2} and data["steps"] == 200
    with np.load(small_reproduction / "runs" / "easy" / "im" / "run00.npz") as z:
        im = data["panels"][1]
        assert (im["p1"], im["p2"], im["collisions"]) == (z["p1"][2], z["p2"][2], z["collisions"][2])
        assert "run00.npz recorded" in im["checked"]


def _copy(folder, tmp_path):
    dest = tmp_path / "copy"
    shutil.copytree(folder, dest)
    return dest


def test_a_run_file_whose_numbers_changed_is_refused_in_one_line_naming_both_values(small_reproduction, tmp_path, capsys):
    folder = _copy(small_reproduction, tmp_path)
    path = folder / "runs" / "easy" / "evite" / "run00.npz"
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    true_p1 = int(arrays["p1"][2])
    arrays["p1"] = arrays["p1"].copy()
    arrays["p1"][2] += 7
    np.savez(path, **arrays)
    assert main(["replay", str(folder), "--method", "evite", "--out", str(tmp_path / "p.html"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err
    assert f"replays as p1 {true_p1}," in err and f"recorded p1 {true_p1 + 7}," in err
    assert not (tmp_path / "p.html").exists()


def test_a_config_changed_after_the_run_is_refused(small_reproduction, tmp_path, capsys):
    folder = _copy(small_reproduction, tmp_path)
    cfg = folder / "config.toml"
    text = cfg.read_text()
    assert "motor_noise = 0.05" in text
    cfg.write_text(text.replace("motor_noise = 0.05", "motor_noise = 0.07"))
    assert main(["replay", str(folder), "--method", "curiosity", "--out", str(tmp_path / "p.html"), "--no-progress"]) == 2
    # the run file records the tree that made it: refused before any epoch is rerun, naming the run file
    err = capsys.readouterr().err
    assert "runs/easy/curiosity/run00.npz: a run of another config than the folder's config.toml" in err


def test_a_phase1_archive_changed_after_the_run_is_refused(small_reproduction, tmp_path, capsys):
    folder = _copy(small_reproduction, tmp_path)
    archive = folder / "phase1" / "easy" / "archive.npz"
    with np.load(archive) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["sensors"] = arrays["sensors"] + np.float32(1)
    np.savez(archive, **arrays)
    assert main(["replay", str(folder), "--method", "evite", "--out", str(tmp_path / "p.html"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "no such discretisation" in err and "is not the one the run read" in err


def test_an_explore_folder_replays_against_its_epochs_csv(small_reproduction, tmp_path, capsys):
    out = tmp_path / "ex"
    assert main(["explore", "--methods", "im", "--arenas", "maze", "--phase1", str(small_reproduction / "phase1" / "easy"),
                 "--epochs", "2", "--steps", "150", "--seed", "12", "--lam", "40", "--mu", "10", "--restarts", "1",
                 "--out", str(out), "--no-progress"]) == 0
    capsys.readouterr()
    page = tmp_path / "ex.html"
    assert main(["replay", str(out), "--out", str(page), "--no-progress"]) == 0
    said = capsys.readouterr().out
    assert "IM: epoch 1:" in said and "epochs.csv recorded" in said
    data = page_data(page.read_text())
    assert data["panels"][0]["arena"]["name"] == "maze" and data["steps"] == 150


def test_a_table_file_replays_as_the_standalone_binary_runs_it(small_reproduction, tmp_path, capsys, controller_binary):
    table = small_reproduction / "runs" / "easy" / "evite" / "run00.evtab"
    page = tmp_path / "t.html"
    assert main(["replay", str(table), "--arenas", "maze", "--seed", "5", "--steps", "120", "--epoch", "1", "--out",
                 str(page), "--no-progress"]) == 0
    said = capsys.readouterr().out
    got = subprocess.run([controller_binary, "sim", "--table", str(table), "--arena", str(arenas.arena_path("maze")),
                          "--epochs", "2", "--steps", "120", "--seed", "5"], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    epoch, p1, p2, collisions = got[2].split(",")
    assert f"epoch 1: p1 {p1}, p2 {p2}, collisions {collisions}; no record to check against" in said


@pytest.mark.parametrize("args, says", [
    (["--epoch", "3"], "--epoch 3: "),
    (["--epoch", "-1"], "--epoch -1: "),
    (["--method", "braitenberg"], "--method braitenberg: "),
    (["--arenas", "maze"], "--arenas maze: "),
    (["--run", "1"], "--run 1: "),
    (["--seed", "4"], "--seed and --steps are for a table file"),
])
def test_a_reproduction_refuses_what_it_does_not_hold_in_one_line(small_reproduction, tmp_path, capsys, args, says):
    assert main(["replay", str(small_reproduction), *args, "--out", str(tmp_path / "p.html"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and says in err


def test_bad_paths_are_refused_in_one_line(small_reproduction, tmp_path, capsys):
    table = small_reproduction / "runs" / "easy" / "evite" / "run00.evtab"
    cases = [
        ([str(tmp_path / "nothing")], "no such run folder or table file"),
        ([str(table)], "a table file runs in an arena: give --arenas"),
        ([str(small_reproduction / "config.toml"), "--arenas", "easy"], "config.toml: "),
        ([str(tmp_path)], "neither a reproduction folder"),
        ([str(small_reproduction), "--out", str(tmp_path)], "--out is a folder"),
    ]
    for args, says in cases:
        out = [] if "--out" in args else ["--out", str(tmp_path / "p.html")]
        assert main(["replay", *args, *out, "--no-progress"]) == 2, args
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and says in err, (args, err)


def test_replay_counts_each_methods_epochs_on_stderr_unless_no_progress(small_reproduction, tmp_path, capsys):
    assert main(["replay", str(small_reproduction), "--method", "im", "evite", "--out", str(tmp_path / "a.html")]) == 0
    err = capsys.readouterr().err
    assert "replay IM" in err and "replay EvITE" in err and "3/3" in err
    assert main(["replay", str(small_reproduction), "--out", str(tmp_path / "b.html"), "--no-progress"]) == 0
    assert capsys.readouterr().err == ""
