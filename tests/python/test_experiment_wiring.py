"""How methods and readings are wired into the experiment, in the fast suite: the task of every (arena, method, run),
the phase 1 it reads, the tree it runs under, and the controller each method starts with. (The measures' wiring is
test_experiment_table1's, the default reading's test_default_reading's.)"""

from pathlib import Path

import numpy as np
import pytest

from evite import arenas, params
from evite.evolution.archive import load_archive
from evite.evolution.run import load_best
from evite.experiment import one_run
from evite.experiment.layout import phase1_runs, result_path, run_seed
from evite.experiment.plan import tasks
from evite.params import Config, read_toml
from evite.phase2.discretise import discretisation_path, load_discretisation

ARENAS = ("easy", "graph", "maze")
#: every method, and the control (evite_local: EvITE whose phase 1 ran on the target arena) where phase 1 did not run
METHODS = ("curiosity", "im", "evite", "evite_local", "braitenberg", "random")


def _tasks(config, root):
    p1 = phase1_runs(config, root)
    return p1, tasks(config, root, p1, {key: root / f"disc-{key[0]}-{key[1]}.npz" for key in p1})


@pytest.mark.parametrize("reading", ["third", "first"])
def test_every_run_reads_its_methods_phase_1_and_runs_the_whole_tree(tmp_path, reading):
    # the quick preset with the control too (the preset itself leaves it out)
    config = params.with_reading(params.preset("quick"), reading).with_values({"experiment.methods": METHODS})
    assert config.experiment.arenas == ARENAS and config.experiment.methods == METHODS
    p1, items = _tasks(config, tmp_path)
    assert set(p1) == {(a, None) for a in ARENAS}  # one phase 1 per arena, shared by its runs
    assert [(t["arena"], t["method"], t["run"]) for t in items] == [
        (a, m, r) for a in ARENAS for m in METHODS if not (a == "easy" and m == "evite_local") for r in range(5)]
    for t in items:
        source = t["arena"] if t["method"] == "evite_local" else "easy"
        assert t["phase1"] == str(tmp_path / "phase1" / source)
        assert t["discretisation"] == str(tmp_path / f"disc-{source}-None.npz")
        assert Config().with_values(t["config"]) == config  # the reading reaches every run
    for (arena, _), (d, c) in p1.items():
        assert c == config.with_values({"phase1.arena": arena})


def test_with_a_phase_1_per_run_each_run_reads_its_own_seeded_one(tmp_path):
    config = params.preset("quick").with_values({"experiment.methods": METHODS})  # the default: a phase 1 per run
    p1, items = _tasks(config, tmp_path)
    assert set(p1) == {(a, r) for a in ARENAS for r in range(5)}
    for (arena, r), (d, c) in p1.items():
        assert d == tmp_path / "phase1" / arena / f"run{r:02d}"
        assert c == config.with_values({"phase1.arena": arena, "seed": run_seed(config, arena, "phase1", r)})
    assert len({c.seed for _, c in p1.values()}) == len(p1)
    for t in items:
        source = t["arena"] if t["method"] == "evite_local" else "easy"
        assert t["phase1"] == str(tmp_path / "phase1" / source / f"run{t['run']:02d}")
        assert t["discretisation"] == str(tmp_path / f"disc-{source}-{t['run']}.npz")


@pytest.fixture(scope="module")
def phase1(small_reproduction):
    """The small reproduction's phase 1, its discretisation and config."""
    config = read_toml(small_reproduction / "config.toml")
    d = small_reproduction / "phase1" / "easy"
    return d, load_discretisation(discretisation_path(d, config)), config


def _start(config, method, d, disc):
    return one_run.method_controller(config, method, arena=arenas.load("easy"), phase1=d, run=0, run_seed=7, disc=disc)


def test_each_method_starts_with_its_own_controller(phase1):
    d, disc, config = phase1
    made = {m: _start(config, m, d, disc) for m in ("curiosity", "im", "evite", "evite_local", "braitenberg", "random")}
    assert {m: type(c).__name__ for m, c in made.items()} == {
        "curiosity": "NeuralController", "im": "Controller", "evite": "Controller", "evite_local": "Controller",
        "braitenberg": "BraitenbergController", "random": "RandomController"}
    # Curiosity: phase 1's best network; IM: empty tables; EvITE: the same, which learned every trajectory of K
    np.testing.assert_array_equal(made["curiosity"].genome, load_best(d / "best.npz")[0][0])
    assert made["im"].window_sizes().sum() == 0
    k = load_archive(d / "archive.npz")
    filled = _start(config, "im", d, disc)
    for g in range(k.sensors.shape[0]):
        for e in range(k.sensors.shape[1]):
            filled.learn_trajectory(k.sensors[g, e], k.motors[g, e])
    assert made["evite"].window_sizes().sum() > 0
    for m in ("evite", "evite_local"):  # the control is EvITE from the phase 1 it is given
        np.testing.assert_array_equal(made[m].window_sizes(), filled.window_sizes())
        np.testing.assert_array_equal(made[m].q_matrix(), filled.q_matrix())
    with pytest.raises(ValueError, match="unknown method 'evite_locale': registered methods are braitenberg, curiosity"):
        _start(config, "evite_locale", d, disc)


def test_a_run_of_the_control_is_evite_from_the_phase_1_its_task_names(phase1, tmp_path, monkeypatch):
    d, _, config = phase1
    asked = []
    real = one_run.method_controller

    def spy(config, method, *, arena, phase1, run, run_seed, disc):
        asked.append((method, Path(phase1), arena.name, run, run_seed))
        return real(config, method, arena=arena, phase1=phase1, run=run, run_seed=run_seed, disc=disc)

    monkeypatch.setattr(one_run, "method_controller", spy)
    config = config.with_values({"experiment.epochs": 2, "sim.steps": 40})
    task = {"out": str(tmp_path), "phase1": str(d), "config": config.to_dict(), "arena": "maze", "method": "evite_local",
            "run": 2, "discretisation": str(discretisation_path(d, config))}
    one_run.run_one(task)
    seed = run_seed(config, "maze", "evite_local", 2)
    assert asked == [("evite_local", d, "maze", 2, seed)]
    with np.load(result_path(tmp_path, "maze", "evite_local", 2)) as z:
        assert (str(z["arena"]), str(z["method"]), int(z["run"]), int(z["seed"])) == ("maze", "evite_local", 2, seed)
        assert z["p1"].shape == (2,) and z["modes"].sum() == 2 * 40
    # only a first run keeps its learned tables
    assert not result_path(tmp_path, "maze", "evite_local", 2).with_suffix(".evtab").exists()
