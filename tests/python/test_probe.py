"""The phase-1 fitness of reference robots (evite.evolution.probe, `evite probe`): each robot's figures against
its own rollouts scored independently, the avoider's rank, phase1.md's columns and the command's bad input."""

import numpy as np
import pytest

from evite import _core, arenas
from evite.cli import main
from evite.evolution import outcome as oc
from evite.evolution import probe
from evite.executors import LocalExecutor
from evite.evolution.fitness import SensorimotorFitness
from evite.evolution.run import load_best, run_evolution, world_seeds
from evite.params import Config, cpp_values

STEPS = 300


@pytest.fixture(scope="module")
def phase1(tmp_path_factory):
    """Two finished tiny phase-1 runs in easy, of seeds 4 and 5."""
    folders = []
    for seed in (4, 5):
        cfg = Config().with_values({"seed": seed, "sim.steps": STEPS, "phase1.generations": 2, "phase1.parents": 2,
                                    "phase1.offspring": 4, "phase1.archive_epochs": 1, "phase1.eval_epochs": 2,
                                    "phase1.clusters": "genome", "phase1.lineages": 1,
                                    "clusters.sensor_space": "distance", "phase1.entropy": "sensor"})
        out = tmp_path_factory.mktemp(f"p1-{seed}")
        with LocalExecutor() as ex:
            run_evolution(cfg, out, executor=ex, progress=False)
        folders.append((cfg, out))
    return folders


def _by_hand(cfg, controller_of_seed, worlds, **reading):
    """The oracle: each world's evaluation simulated here and scored by a fitness made for it alone."""
    world = cpp_values(cfg.sim, "world")
    fits, squares = [], []
    for s in world_seeds(cfg.seed, probe.STREAM_PROBE, 0, worlds):
        o = _core.simulate(arenas.load("easy"), controller_of_seed(s), epochs=cfg.phase1.eval_epochs, steps=STEPS,
                           seed=int(s), record=True, **world)
        f = SensorimotorFitness(eps_sensor=reading.get("eps", cfg.clusters.eps_sensor),
                                eps_motor=cfg.clusters.eps_motor, sensor_space=reading.get("space", "distance"),
                                entropy=reading.get("entropy", "sensor"), ir_table=cfg.sim.ir_table, clusters="genome")
        fits.append(f.score(o["sensors"][None].astype(np.float32), o["motors"][None].astype(np.float32))[0])
        squares += list(o["p1"])
    return float(np.median(fits)), float(np.median(squares))


def test_each_robots_fitness_and_squares_are_its_own_evaluations_scored_alone(phase1):
    cfg, folder = phase1[0]
    got = probe.reference_fitness(cfg, folder)
    best = load_best(folder / "best.npz", config=cfg)[0][0]
    for robot, make in {"best": lambda s: _core.NeuralController(best),
                        "avoider": lambda s: _core.BraitenbergController(),
                        "random": lambda s: _core.RandomController(seed=_core.controller_seed(int(s)))}.items():
        fit, squares = _by_hand(cfg, make, probe.WORLDS)
        assert got[f"fitness_{robot}"] == pytest.approx(fit, abs=1e-12), robot
        assert got[f"squares_{robot}"] == squares, robot
    # the three are not one figure repeated: the avoider covers more than random wheel speeds in 300 steps
    assert got["squares_avoider"] > got["squares_random"]


def test_the_probe_scores_every_reading_asked_and_ranks_the_avoider(phase1):
    (cfg, f4), (_, f5) = phase1
    rows = probe.probe([f4, f5], spaces=("raw", "log"), entropies=("pairs",), eps_factors=(0.5, 2.0),
                       noises=(1.0,), worlds=2)
    assert [(r["sensor_space"], r["eps_sensor"]) for r in rows] == [
        ("raw", 225.0), ("raw", 900.0), ("log", 225.0), ("log", 900.0)]
    for r in rows:
        assert r["networks"] == 2 and r["worlds"] == 2
        fit, _ = _by_hand(cfg, lambda s: _core.BraitenbergController(), 2, space=r["sensor_space"], entropy="pairs",
                          eps=r["eps_sensor"])
        assert r["fitness_avoider"] == pytest.approx(fit, abs=1e-12)
        higher = sum(r[f"fitness_{k}"] > r["fitness_avoider"] for k in probe.ROBOTS)
        assert r["avoider_rank"] == 1 + higher
    md = probe.probe_markdown(rows, ["a", "b"])
    assert md.count("\n| 1 | ") == 4 + 1  # the four readings and the behaviour table's row
    assert f"The avoider ranks first in {sum(r['avoider_rank'] == 1 for r in rows)} of 4 readings" in md
    csv = probe.probe_csv(rows).splitlines()
    assert csv[0].split(",") == list(probe.COLUMNS) and len(csv) == 5


def test_phase1_md_shows_the_reference_robots_fitness(phase1):
    cfg, folder = phase1[0]
    row = {"arena": "easy", "run": 0, "curiosity_p1": 2500.0, "random_p1": 2000.0, "explores": True,
           **oc.outcome(cfg, folder)}
    md = oc.phase1_markdown([row], "run")
    assert "fitness: best / avoider / random" in md
    want = " / ".join(f"{row[f'fitness_{k}']:.2f}" for k in probe.ROBOTS)
    assert f"| {want} |" in md
    n = int(row["fitness_avoider"] > row["fitness_best"])
    assert f"ranks the avoider above the best network in {n} of 1 runs" in md


def test_the_probe_command_writes_its_files_and_refuses_bad_input(phase1, tmp_path, capsys):
    (_, f4), (_, f5) = phase1
    root = f4.parent  # holds both runs' folders (and maybe others of the session): name them instead
    assert main(["probe", str(f4), str(f5), "--out", str(tmp_path / "p"), "--spaces", "raw", "--entropies",
                 "sensor", "--eps-factors", "1", "--ir-noise", "0", "--worlds", "1"]) == 0
    assert "of 1 readings (2 phase-1 runs)" in capsys.readouterr().out
    assert (tmp_path / "p" / "probe.csv").read_text().count("\n") == 2
    for args, says in [(["--spaces", "metres"], "--spaces: unknown metres"),
                       (["--entropies", ""], "--entropies: give at least one value"),
                       (["--eps-factors", "0"], "--eps-factors: a sensor epsilon must be > 0"),
                       (["--ir-noise", "x"], "--ir-noise: not a number"),
                       (["--worlds", "0"], "--worlds: must be >= 1")]:
        assert main(["probe", str(f4), "--out", str(tmp_path / "q"), *args]) == 2
        assert says in capsys.readouterr().err
    assert main(["probe", str(root / "none"), "--out", str(tmp_path / "q")]) == 2
    assert "neither a phase-1 run folder" in capsys.readouterr().err
