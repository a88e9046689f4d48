"""Progress: every long stage of every command names itself on stderr, and --no-progress silences them all."""

import shutil
import subprocess
import sys

import pytest

from evite.cli import main

#: a phase 1 and a phase 2 of a few seconds in all
TINY = ["--generations", "2", "--offspring", "4", "--parents", "2", "--steps", "100", "--archive-epochs", "1",
        "--restarts", "2"]
REPRODUCE = [*TINY, "--arenas", "easy", "--runs", "1", "--epochs", "2", "--executor", "local"]
#: the stages a reproduction goes through
REPRODUCTION_STAGES = ["evolve", "archive: the 2 best re-run", "k-means sensors, k=", "k-means motors, k=", "runs",
                       "report: Table 1"]

#: (command, its arguments before --out, the stage names its stderr must hold)
COMMANDS = {
    "simulate": (["simulate", "--epochs", "2", "--steps", "50"], ["braitenberg in easy"]),
    "evolve": (["evolve", *TINY[:-2], "--workers", "1"], ["evolve", "archive: the 2 best re-run for 1 epochs each"]),
    "explore": (["explore", "--phase1", "PHASE1", "--methods", "evite", "--epochs", "2", "--steps", "100",
                 "--restarts", "2"], ["k-means sensors, k=", "k-means motors, k=", "evite in easy"]),
    "reproduce": (["reproduce", *REPRODUCE], [*REPRODUCTION_STAGES, "replay pages"]),
    "sweep": (["sweep", *REPRODUCE, "--param", "phase2.alpha", "--values", "0.5"], REPRODUCTION_STAGES),
    "screen": (["screen", *REPRODUCE, "--methods", "im,evite"], REPRODUCTION_STAGES),
    "bench evolve": (["bench", "evolve", "--generations", "2", "--offspring", "5", "--steps", "100", "--executor", "local"],
                     ["evolve", "archive: the 5 best re-run"]),
}


@pytest.fixture(scope="module")
def phase1(tmp_path_factory):
    """A finished phase-1 run directory, made once."""
    out = tmp_path_factory.mktemp("phase1")
    r = subprocess.run([sys.executable, "-m", "evite", "evolve", *TINY[:-2], "--workers", "1", "--no-progress",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.slow
@pytest.mark.parametrize("shown", [True, False], ids=["progress", "no-progress"])
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_long_stage_names_itself_on_stderr_unless_no_progress(tmp_path, phase1, command, shown):
    args, stages = COMMANDS[command]
    p1 = tmp_path / "phase1"
    shutil.copytree(phase1, p1)  # each run computes its own discretisation
    args = [str(p1) if a == "PHASE1" else a for a in args]
    out = ["--out", str(tmp_path / "out")] if command != "bench evolve" else []
    r = subprocess.run([sys.executable, "-m", "evite", *args, *out, *([] if shown else ["--no-progress"])],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    if shown:
        missing = [s for s in stages if s not in r.stderr]
        assert missing == [], r.stderr
    else:
        assert r.stderr == ""


def test_the_demo_shows_its_epochs_unless_no_progress(tmp_path, capsys):
    tiny = ["simulate", "--epochs", "3", "--steps", "20"]
    assert main([*tiny, "--out", str(tmp_path / "a")]) == 0
    err = capsys.readouterr().err
    assert "braitenberg in easy" in err and "3/3" in err
    assert main([*tiny, "--no-progress", "--out", str(tmp_path / "b")]) == 0
    assert capsys.readouterr().err == ""


def test_every_command_that_shows_progress_takes_the_same_no_progress_flag():
    from evite.cli import build_parser

    sub = build_parser()._subparsers._group_actions[0].choices
    helps = {name: next((a.help for a in p._actions if "--no-progress" in a.option_strings), None)
             for name, p in sub.items()}
    assert {n for n, h in helps.items() if h} == {"simulate", "explore", "reproduce", "sweep", "screen", "evolve", "bench",
                                                  "replay"}
    assert {h for h in helps.values() if h} == {"no progress bars on stderr"}


def test_counting_the_epochs_leaves_the_run_as_it_was():
    from evite import _core, arenas

    a = arenas.load("easy")
    calls = []
    plain = _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=50, seed=4, record=True)
    counted = _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=50, seed=4, record=True,
                             on_epoch=lambda: calls.append(1))
    assert len(calls) == 3
    for k in ("p1", "p2", "collisions", "poses", "cumulative"):
        assert (plain[k] == counted[k]).all(), k
