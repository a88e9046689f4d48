"""Executors: the same seed gives the same run whatever runs the rollouts."""

from pathlib import Path

import numpy as np
import pytest

from evite.evolution import load_archive, run_evolution
from evite.params import Config
from evite.evolution.executors import DaskExecutor, LocalExecutor, ProcessExecutor, make_executor

CFG = Config().with_values({"phase1.arena": "easy", "phase1.generations": 3, "phase1.parents": 2, "phase1.offspring": 5,
                            "sim.steps": 250, "seed": 7, "phase1.archive_epochs": 1})


def _run(tmp_path, name, executor):
    with executor as ex:
        r = run_evolution(CFG, tmp_path / name, executor=ex, progress=False)
    return (tmp_path / name / "log.csv").read_bytes(), r


@pytest.mark.slow
def test_process_pool_matches_in_process_run(tmp_path):
    log_local, local = _run(tmp_path, "local", LocalExecutor())
    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    assert log_local == log_pool
    np.testing.assert_array_equal(local.best_genomes, pool.best_genomes)
    np.testing.assert_array_equal(load_archive(local.archive_path).sensors, load_archive(pool.archive_path).sensors)


@pytest.mark.slow
def test_dask_local_cluster_matches_process_pool(tmp_path):

    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    log_dask, dask = _run(tmp_path, "dask", DaskExecutor(workers=2, processes=True))
    assert log_pool == log_dask
    np.testing.assert_array_equal(pool.best_genomes, dask.best_genomes)
    np.testing.assert_array_equal(load_archive(pool.archive_path).motors, load_archive(dask.archive_path).motors)


def test_process_pool_trajectories_through_shared_memory_equal_in_process_ones():
    # a small call, a larger one (the block grows), a smaller one again (the block is reused)
    from evite import _core
    from evite.evolution.config import arena_text
    from evite.evolution.executors import RolloutSpec

    source, text, _ = arena_text("easy")
    rng = np.random.default_rng(3)
    calls = [(3, 1), (7, 2), (2, 1)]
    pool = ProcessExecutor(workers=2)
    names = set()
    try:
        for n, epochs in calls:
            spec = RolloutSpec(text, source, epochs=epochs, steps=120, motor_noise=0.05, ir_noise_scale=1.0)
            genomes = rng.normal(0, 1, (n, _core.GENOME_SIZE)).astype(np.float32)
            seeds = np.arange(n, dtype=np.uint64) + 10
            want = LocalExecutor().rollout(spec, genomes, seeds)
            got = pool.rollout(spec, genomes, seeds)
            names.add(pool._shm.name)
            for field in ("sensors", "motors", "collisions"):
                np.testing.assert_array_equal(getattr(got, field), getattr(want, field))
            assert got.sensors.shape == (n, epochs, 120, 8) and got.collisions.shape == (n, epochs)
    finally:
        pool.close()
    assert len(names) == 2  # grown once, then reused
    for name in names:  # every block is unlinked
        assert not (Path("/dev/shm") / name.lstrip("/")).exists()


def test_unknown_executor_and_misplaced_scheduler_are_refused():
    with pytest.raises(ValueError, match="unknown executor 'gpu'"):
        make_executor("gpu")
    with pytest.raises(ValueError, match="--scheduler needs --executor dask"):
        make_executor("process", scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(ValueError, match="workers must be >= 1"):
        ProcessExecutor(workers=0)


def _square(x: int) -> int:
    return x * x


@pytest.mark.parametrize("make", [LocalExecutor, lambda: ProcessExecutor(workers=2),
                                  lambda: DaskExecutor(workers=2, processes=False)])
def test_map_unordered_runs_every_task_once(make):
    with make() as ex:
        got = list(ex.map_unordered(_square, range(12)))
    assert sorted(got) == [k * k for k in range(12)]
