"""Novelty search as phase 1's fitness: its descriptors and novelty against hand-computed values, its archive by
threshold and at random, its checkpoint, the poses it reads from every executor, and a run of phase 1 by it."""

import numpy as np
import pytest

from types import SimpleNamespace

from evite.evolution.novelty import NoveltyFitness, descriptors, novelty, novelty_of


def _fitness(seed=0, **params):
    """Novelty search as a run of seed ``seed`` makes it, its other parameters at their defaults."""
    return novelty(SimpleNamespace(seed=seed), **params)


def _poses(points):
    """Poses (N, 1, 3, 3) whose epoch ends at each (x, y) of ``points`` (earlier steps elsewhere)."""
    p = np.zeros((len(points), 1, 3, 3), np.float32)
    p[:, 0, :2, :2] = 99.0
    p[:, 0, 2, :2] = points
    return p


def test_novelty_is_the_mean_distance_to_the_k_nearest_of_the_others_and_the_archive():
    # by hand: population (0, 0), (3, 0), (0, 4); archive (6, 8); k = 2
    #   (0, 0): others at 3, 4 and archive 10: (3 + 4) / 2 = 3.5
    #   (3, 0): (0, 0) 3, (0, 4) 5, (6, 8) sqrt(9 + 64) = 8.544: (3 + 5) / 2 = 4
    #   (0, 4): (0, 0) 4, (3, 0) 5, (6, 8) sqrt(36 + 16) = 7.211: (4 + 5) / 2 = 4.5
    pop = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]])
    archive = np.array([[6.0, 8.0]])
    np.testing.assert_allclose(novelty_of(pop, archive, 2), [3.5, 4.0, 4.5])
    # k = 3: every other and the archive: (3 + 4 + 10) / 3, (3 + 5 + sqrt(73)) / 3, (4 + 5 + sqrt(52)) / 3
    np.testing.assert_allclose(novelty_of(pop, archive, 3),
                               [17 / 3, (8 + np.sqrt(73)) / 3, (9 + np.sqrt(52)) / 3])
    # k beyond the neighbours there are: all of them; a genome with none: 0
    np.testing.assert_allclose(novelty_of(pop, np.zeros((0, 2)), 15), [3.5, 4.0, 4.5])
    assert novelty_of(pop[:1], np.zeros((0, 2)), 15).tolist() == [0.0]


def test_descriptors_are_the_end_positions_or_positions_sampled_over_each_epoch():
    poses = np.zeros((2, 2, 8, 3), np.float32)
    poses[..., 0] = np.arange(8)  # x = the step
    poses[..., 1] = np.array([[10, 20], [30, 40]])[:, :, None]  # y: one value per (genome, epoch)
    poses[..., 2] = 7.0  # the heading is no part of them
    np.testing.assert_array_equal(descriptors(poses), [[7, 10, 7, 20], [7, 30, 7, 40]])
    # 4 samples of 8 steps: after steps 1, 3, 5 and 7
    d = descriptors(poses, descriptor="sampled", samples=4)
    np.testing.assert_array_equal(d[0], [1, 10, 3, 10, 5, 10, 7, 10, 1, 20, 3, 20, 5, 20, 7, 20])
    with pytest.raises(ValueError, match="samples must be in \\[1, 8\\]"):
        descriptors(poses, descriptor="sampled", samples=9)


def test_the_threshold_archive_takes_the_novel_and_adapts_its_threshold():
    f = _fitness(k=1, rho_min=2.5, raise_above=1, lower_after=6)
    # with k = 1 and an empty archive: (0, 0) and (3, 0) are 3 apart; (0, 10) is 10 from (0, 0), sqrt(109) from (3, 0)
    got = f.score(_poses([[0.0, 0.0], [3.0, 0.0], [0.0, 10.0]]))
    np.testing.assert_allclose(got, [3.0, 3.0, 10.0])
    # all three above 2.5 joined; more than raise_above = 1 did: the threshold rose by 20 %
    assert f.archive.tolist() == [[0.0, 0.0], [3.0, 0.0], [0.0, 10.0]] and f.rho == pytest.approx(3.0)
    # next: (0, 1) is 1 from (0, 0), (3, 1) 1 from (3, 0): none joins; once 6 evaluations have added none, -5 %
    f.score(_poses([[0.0, 1.0], [3.0, 1.0]]))
    assert len(f.archive) == 3 and f.rho == pytest.approx(3.0) and f.quiet == 2
    f.score(_poses([[0.0, 1.0], [3.0, 1.0], [0.0, 9.0], [3.0, 0.5]]))
    assert len(f.archive) == 3 and f.rho == pytest.approx(3.0 * 0.95) and f.quiet == 0


def test_the_random_archive_takes_each_with_its_probability_from_the_seed_alone():
    points = np.random.default_rng(1).uniform(0, 1, (400, 2))
    a = _fitness(archive="random", add_probability=0.25, seed=5)
    b = _fitness(archive="random", add_probability=0.25, seed=5)
    a.score(_poses(points))
    b.score(_poses(points))
    np.testing.assert_array_equal(a.archive, b.archive)  # the same draws: no generator state
    assert 60 < len(a.archive) < 140  # 100 expected of 400; a fixed seed, so a fixed count
    c = _fitness(archive="random", add_probability=0.25, seed=6)
    c.score(_poses(points))
    assert c.archive.tolist() != a.archive.tolist()


def test_a_checkpointed_archive_resumes_as_it_was():
    f = _fitness(k=2, rho_min=0.5)
    f.score(_poses([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]]))
    g = NoveltyFitness.from_state(f.state())
    nxt = _poses([[5.0, 5.0], [0.5, 0.5]])
    np.testing.assert_array_equal(f.score(nxt), g.score(nxt))
    np.testing.assert_array_equal(f.archive, g.archive)
    assert (f.rho, f.quiet, f.generation) == (g.rho, g.quiet, g.generation)


@pytest.mark.parametrize("kw, says", [({"descriptor": "start"}, "descriptor must be one of end, sampled"),
                                      ({"archive": "all"}, "archive must be one of threshold, random"),
                                      ({"k": 0}, "k must be >= 1"), ({"rho_min": 0.0}, "rho_min must be > 0"),
                                      ({"add_probability": 2.0}, "add_probability must be in [0, 1]")])
def test_bad_parameters_are_refused_naming_them(kw, says):
    with pytest.raises(ValueError) as e:
        _fitness(**kw)
    assert says in str(e.value)


def test_the_poses_reach_the_fitness_from_every_executor_as_in_process():
    from evite import _core
    from evite.arenas import arena_text
    from evite.executors import LocalExecutor, ProcessExecutor, RolloutSpec

    source, text, _ = arena_text("easy")
    spec = RolloutSpec(text, source, {"epochs": 2, "steps": 90, "poses": True})
    genomes = np.random.default_rng(4).normal(0, 1, (5, _core.GENOME_SIZE)).astype(np.float32)
    seeds = np.arange(5, dtype=np.uint64) + 3
    want = LocalExecutor().rollout(spec, genomes, seeds)
    assert want.poses.shape == (5, 2, 90, 3)
    # the poses are the path the motors drove: they move, and epoch 1 starts again near the start pose
    start = _core.parse_arena(text, source).start
    assert np.abs(np.diff(want.poses[:, 0, :, :2], axis=1)).sum() > 0
    assert np.hypot(want.poses[:, 1, 0, 0] - start.x, want.poses[:, 1, 0, 1] - start.y).max() < 0.01
    with ProcessExecutor(workers=2) as pool:
        got = pool.rollout(spec, genomes, seeds)
    np.testing.assert_array_equal(got.poses, want.poses)
    np.testing.assert_array_equal(got.sensors, want.sensors)
    assert LocalExecutor().rollout(spec.with_options(poses=False), genomes, seeds).poses is None


@pytest.mark.slow
def test_phase_1_by_novelty_search_runs_resumes_and_records_its_fitness(tmp_path, capsys):
    from evite.cli import main
    from evite.evolution.run import read_log
    from evite.params import read_toml

    entropy = ["evolve", "--arena", "easy", "--generations", "4", "--parents", "2", "--offspring", "6", "--steps",
               "200", "--archive-epochs", "1", "--seed", "3", "--no-progress", "--executor", "local"]
    args = [*entropy, "--phase1-fitness", "novelty", "--fitness-param", "k=3"]
    assert main([*args, "--out", str(tmp_path / "whole")]) == 0
    assert "m, n_s 0, n_a 0" in capsys.readouterr().out  # novelty is a distance; no clusters
    config = read_toml(tmp_path / "whole" / "config.toml")
    assert config.fitness() == ("novelty", {"descriptor": "end", "samples": 8, "k": 3, "archive": "threshold",
                                            "rho_min": 0.1, "raise_above": 4, "lower_after": 2500,
                                            "add_probability": 0.05})
    # two generations, then resumed: the same run as an uninterrupted one (its archive in the checkpoint)
    from evite.executors import LocalExecutor
    from evite.evolution.run import run_evolution

    run_evolution(config, tmp_path / "split", executor=LocalExecutor(), stop_after=2, progress=False)
    run_evolution(config, tmp_path / "split", executor=LocalExecutor(), resume=True, progress=False)
    assert read_log(tmp_path / "split" / "log.csv") == read_log(tmp_path / "whole" / "log.csv")
    for f in ("best.npz", "archive.npz"):
        assert (tmp_path / "split" / f).read_bytes() == (tmp_path / "whole" / f).read_bytes()
    # the fitness decides the run: an entropy phase 1 in the folder is another config
    assert main([*entropy, "--out", str(tmp_path / "whole"), "--resume"]) == 2
    assert "fitness." in capsys.readouterr().err


@pytest.mark.slow
def test_dask_brings_the_poses_back_in_genome_order():
    from evite import _core
    from evite.arenas import arena_text
    from evite.executors import DaskExecutor, LocalExecutor, RolloutSpec

    source, text, _ = arena_text("maze")
    spec = RolloutSpec(text, source, {"epochs": 1, "steps": 60, "poses": True})
    genomes = np.random.default_rng(8).normal(0, 1, (5, _core.GENOME_SIZE)).astype(np.float32)
    seeds = np.arange(5, dtype=np.uint64)
    want = LocalExecutor().rollout(spec, genomes, seeds)
    with DaskExecutor(workers=2, processes=True) as dask:
        got = dask.rollout(spec, genomes, seeds)
    np.testing.assert_array_equal(got.poses, want.poses)
