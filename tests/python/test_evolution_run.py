"""The phase-1 run: it evolves, it resumes exactly, it writes its outputs, it refuses bad input."""

import numpy as np
import pytest

from evite import _core
from evite.evolution import load_archive, load_best, read_log, run_evolution
from evite.cli import main
from evite.arenas import resolve_arena
from evite.executors import LocalExecutor
from evite.evolution.fitness import SensorimotorFitness
from evite.params import Config, read_toml



def phase1(**fields):
    """A tree with phase-1 fields set by short name (seed and sim.steps included), of one lineage unless told: the
    run's files at the top of its folder."""
    top = {"seed": "seed", "steps": "sim.steps"}
    return Config().with_values({"phase1.lineages": 1, **{top.get(k, f"phase1.{k}"): v for k, v in fields.items()}})


SMALL = phase1(arena="easy", generations=6, parents=3, offspring=6, steps=300, seed=11, archive_epochs=2)


def _fresh_fitness(genome, *, seed, epochs=4, steps=1000):
    """The oracle: a genome's entropy on fresh clusters and unseen world seeds."""
    arena = _core.load_arena(str(resolve_arena("easy")))
    r = _core.rollout_genomes(arena, genome[None].astype(np.float32), np.array([seed], np.uint64), epochs=epochs,
                              steps=steps)
    return float(SensorimotorFitness(eps_sensor=Config().clusters.eps_sensor, eps_motor=Config().clusters.eps_motor).score(r["sensors"], r["motors"])[0])


@pytest.mark.slow
def test_seeded_evolution_on_easy_beats_generation_zero(tmp_path):
    cfg = phase1(arena="easy", generations=20, parents=3, offspring=10, steps=1000, seed=2, archive_epochs=1)
    with LocalExecutor() as ex:
        first = run_evolution(cfg.with_values({"phase1.generations": 1}), tmp_path / "g0", executor=ex, progress=False)
        last = run_evolution(cfg, tmp_path / "g20", executor=ex, progress=False)
    # the log: the best kept after 20 generations beats generation 0's best
    assert last.log[-1]["elite"] > last.log[0]["best"]
    assert last.log[0] == first.log[0]
    # the independent check: re-scored on fresh clusters and unseen seeds, the
    # final best beats the best of generation 0
    before = np.mean([_fresh_fitness(first.best_genomes[0], seed=s) for s in (101, 102)])
    after = np.mean([_fresh_fitness(last.best_genomes[0], seed=s) for s in (101, 102)])
    assert after > before


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["es", "cmaes"])
def test_killed_and_resumed_run_equals_uninterrupted(tmp_path, algo):
    cfg = SMALL.with_values({"phase1.algo": algo})
    with LocalExecutor() as ex:
        whole = run_evolution(cfg, tmp_path / "whole", executor=ex, progress=False)
        part = run_evolution(cfg, tmp_path / "split", executor=ex, progress=False, stop_after=3)
        assert not part.finished and part.generations_done == 3
        assert not (tmp_path / "split" / "archive.npz").exists()
        resumed = run_evolution(cfg, tmp_path / "split", executor=ex, progress=False, resume=True)
    assert resumed.finished
    assert (tmp_path / "whole" / "log.csv").read_bytes() == (tmp_path / "split" / "log.csv").read_bytes()
    gw, fw = load_best(tmp_path / "whole" / "best.npz")
    gs, fs = load_best(tmp_path / "split" / "best.npz")
    np.testing.assert_array_equal(gw, gs)
    np.testing.assert_array_equal(fw, fs)
    aw, as_ = load_archive(whole.archive_path), load_archive(resumed.archive_path)
    np.testing.assert_array_equal(aw.sensors, as_.sensors)
    np.testing.assert_array_equal(aw.motors, as_.motors)
    assert (whole.n_s, whole.n_a) == (resumed.n_s, resumed.n_a)


@pytest.mark.parametrize("clusters", ["genome", "run"])
def test_outputs_of_a_run(tmp_path, clusters):
    config = SMALL.with_values({"phase1.clusters": clusters})
    with LocalExecutor() as ex:
        r = run_evolution(config, tmp_path, executor=ex, progress=False)
    for name in ("config.toml", "log.csv", "checkpoint.npz", "best.npz", "archive.npz", "fitness.png"):
        assert (tmp_path / name).is_file(), name
    assert read_toml(tmp_path / "config.toml") == config
    log = read_log(tmp_path / "log.csv")
    assert [row["generation"] for row in log] == list(range(6))
    assert log == r.log
    assert all(row["n_s"] >= 1 and row["n_a"] >= 1 for row in log)
    if clusters == "run":
        assert all(b["n_s"] >= a["n_s"] for a, b in zip(log, log[1:]))  # the run's clusters only grow
    k = load_archive(r.archive_path)
    assert k.sensors.shape == (3, 2, 300, 8) and k.motors.shape == (3, 2, 300, 2)
    assert k.sensor_vectors.shape == (3 * 2 * 300, 8)
    np.testing.assert_array_equal(k.genomes, r.best_genomes)
    # the archive replays: genome 0 re-run with its seed gives its trajectory
    arena = _core.load_arena(str(resolve_arena("easy")))
    again = _core.rollout_genomes(arena, k.genomes[:1], k.seeds[:1], epochs=2, steps=300)
    np.testing.assert_array_equal(again["sensors"][0], k.sensors[0])
    assert 1 <= k.n_a and 1 <= k.n_s
    with np.load(tmp_path / "archive.npz", allow_pickle=False) as z:
        assert "sensors" in z.files


def test_bad_inputs_are_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown arena 'nowhere'"):
        run_evolution(SMALL.with_values({"phase1.arena": "nowhere"}), tmp_path / "a", progress=False)
    with pytest.raises(ValueError, match="'phase1.generations' must be >= 1, got -3"):
        SMALL.with_values({"phase1.generations": -3})
    with pytest.raises(FileNotFoundError, match="no checkpoint to resume"):
        run_evolution(SMALL, tmp_path / "b", resume=True, progress=False)
    with LocalExecutor() as ex:
        run_evolution(SMALL, tmp_path / "c", executor=ex, progress=False, stop_after=1)
        with pytest.raises(ValueError, match=r"another config \(seed: checkpoint 11, now 12\)"):
            run_evolution(SMALL.with_values({"seed": 12}), tmp_path / "c", executor=ex, resume=True, progress=False)
        with pytest.raises(ValueError, match="already holds a run"):
            run_evolution(SMALL, tmp_path / "c", executor=ex, progress=False)


def test_cli_refuses_bad_input_in_one_line(tmp_path, capsys):
    assert main(["evolve", "--arena", "nowhere", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("evite evolve: error: unknown arena 'nowhere'") and err.count("\n") == 1
    assert main(["evolve", "--generations", "-1", "--out", str(tmp_path / "y")]) == 2
    assert "'phase1.generations' must be >= 1, got -1" in capsys.readouterr().err
    assert main(["evolve", "--out", str(tmp_path / "z"), "--resume"]) == 2
    assert "no checkpoint to resume" in capsys.readouterr().err


def params_of(args):
    """The tree ``evite evolve`` runs with these arguments."""
    from evite.cli import build_parser
    from evite.params import config_from_args

    return config_from_args(build_parser().parse_args(args), Config())


def test_cli_runs_and_resumes(tmp_path, capsys):
    args = ["evolve", "--arena", "easy", "--generations", "3", "--offspring", "4", "--parents", "2", "--steps", "200",
            "--archive-epochs", "1", "--seed", "5", "--workers", "1", "--no-progress", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "3 generations" in out
    # what the phase 1 gave: its phase1.md, and a line saying so, with the best network's p1 against random actions'
    from evite.evolution.outcome import best_network_p1

    p1, rnd = best_network_p1(params_of(args), tmp_path)
    assert f"the best network's p1 {p1:.0f} (random actions {rnd:.0f})" in out
    row = [line for line in (tmp_path / "phase1.md").read_text().splitlines() if line.startswith("| easy")]
    assert len(row) == 1 and row[0].split(" | ")[2:4] == [f"{p1:.0f}", f"{rnd:.0f}"]
    log = (tmp_path / "log.csv").read_bytes()
    assert main(args[:4] + ["4"] + args[5:] + ["--resume"]) == 0
    assert (tmp_path / "log.csv").read_bytes().startswith(log)
    assert len(read_log(tmp_path / "log.csv")) == 4
    assert main(args[:-2] + ["--seed", "6", "--resume", "--out", str(tmp_path)]) == 2
    assert "another config" in capsys.readouterr().err


@pytest.mark.slow
def test_reevaluate_parents_and_start_jitter_runs_are_reproducible(tmp_path):
    small = SMALL.with_values({"phase1.generations": 3, "sim.steps": 150})
    cfg = small.with_values({"phase1.reevaluate_parents": True, "phase1.start_jitter_m": 0.01,
                             "phase1.start_jitter_rad": 0.3})
    with LocalExecutor() as ex:
        a = run_evolution(cfg, tmp_path / "a", executor=ex, progress=False)
        b = run_evolution(cfg, tmp_path / "b", executor=ex, progress=False)
        plain = run_evolution(small, tmp_path / "c", executor=ex, progress=False)
    assert (tmp_path / "a" / "log.csv").read_bytes() == (tmp_path / "b" / "log.csv").read_bytes()
    # generation 0 asks lam, later ones mu + lam
    assert [r["evaluations"] for r in a.log] == [6, 15, 24]
    assert [r["evaluations"] for r in plain.log] == [6, 12, 18]
    assert a.log[0]["best"] != plain.log[0]["best"]  # jittered starts change the very first rollouts
    with pytest.raises(ValueError, match="reevaluate_parents' needs phase1.algo = es"):
        SMALL.with_values({"phase1.algo": "cmaes", "phase1.reevaluate_parents": True})


def test_resume_removes_the_temporaries_of_a_killed_writer(tmp_path):
    import subprocess
    import sys
    import uuid

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / "run" / f".log.csv.{int(dead.stdout)}.{uuid.uuid4().hex}.tmp"
    with LocalExecutor() as ex:
        run_evolution(SMALL, tmp_path / "run", executor=ex, progress=False, stop_after=1)
        stale.write_text("a killed writer's half file")
        run_evolution(SMALL.with_values({"phase1.generations": 2}), tmp_path / "run", executor=ex, progress=False, resume=True,
                      stop_after=2)
    assert not stale.exists()
    assert not [p for p in (tmp_path / "run").iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize("algo", ["es", "cmaes"])
def test_the_best_of_the_last_generation_are_its_genomes_ranked_by_their_scores_there(tmp_path, algo):
    from evite.evolution.run import load_population

    cfg = SMALL.with_values({"phase1.algo": algo, "phase1.best_of": "generation"})
    with LocalExecutor() as ex:
        r = run_evolution(cfg, tmp_path, executor=ex, progress=False)
    genomes, fitness = load_population(tmp_path / "best.npz")
    assert genomes.shape == (6, _core.GENOME_SIZE) and fitness.shape == (6,)
    order = np.argsort(-fitness, kind="stable")[:3]
    np.testing.assert_array_equal(r.best_genomes, genomes[order])
    np.testing.assert_array_equal(r.best_fitness, fitness[order])
    # the last row of the log scored those genomes: its best is the best of them
    assert read_log(tmp_path / "log.csv")[-1]["best"] == pytest.approx(fitness.max())


def test_elite_since_is_the_generation_the_best_kept_genome_first_led(tmp_path):
    with LocalExecutor() as ex:
        run_evolution(SMALL, tmp_path, executor=ex, progress=False)
    log = read_log(tmp_path / "log.csv")
    assert log[0]["elite_since"] == 0
    for a, b in zip(log, log[1:]):
        # plus-selection keeps an elite until a better one comes: its fitness changes exactly when it does
        assert (b["elite_since"] == a["elite_since"]) == (b["elite"] == a["elite"])
        assert b["elite_since"] in (a["elite_since"], b["generation"])


def test_a_run_of_lineages_takes_the_best_of_each_independent_run_in_turn(tmp_path):
    from evite.evolution.run import lineage_config

    cfg = SMALL.with_values({"phase1.lineages": 2, "phase1.generations": 3})
    with LocalExecutor() as ex:
        r = run_evolution(cfg, tmp_path / "both", executor=ex, progress=False)
        # the oracle: each lineage run alone, as an ordinary phase 1 of its own tree
        alone = [run_evolution(lineage_config(cfg, k), tmp_path / f"alone{k}", executor=ex, progress=False)
                 for k in range(2)]
    assert lineage_config(cfg, 0).seed != lineage_config(cfg, 1).seed != cfg.seed
    for k in range(2):
        assert (tmp_path / "both" / f"lineage{k}" / "log.csv").read_bytes() == (tmp_path / f"alone{k}" / "log.csv").read_bytes()
    # P = 3: lineage 0's best, lineage 1's best, lineage 0's second, ordered by fitness
    taken = [(alone[0].best_genomes[0], alone[0].best_fitness[0]), (alone[1].best_genomes[0], alone[1].best_fitness[0]),
             (alone[0].best_genomes[1], alone[0].best_fitness[1])]
    order = np.argsort([-f for _, f in taken], kind="stable")
    np.testing.assert_array_equal(r.best_genomes, np.stack([taken[i][0] for i in order]))
    np.testing.assert_array_equal(r.best_fitness, [taken[i][1] for i in order])
    k = load_archive(r.archive_path)
    np.testing.assert_array_equal(k.genomes, r.best_genomes)
    # the run is finished as any phase 1: found done, it runs nothing again
    from evite.evolution.run import finished_run

    assert finished_run(cfg, tmp_path / "both")
    before = (tmp_path / "both" / "archive.npz").read_bytes()
    with LocalExecutor() as ex:
        again = run_evolution(cfg, tmp_path / "both", executor=ex, progress=False)
    assert (tmp_path / "both" / "archive.npz").read_bytes() == before
    np.testing.assert_array_equal(again.best_genomes, r.best_genomes)
