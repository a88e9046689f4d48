"""Executors: the same seed gives the same run whatever runs the rollouts."""

import numpy as np
import pytest

from evite.evolution import EvolutionConfig, load_archive, run_evolution
from evite.evolution.executors import DaskExecutor, LocalExecutor, ProcessExecutor, make_executor

CFG = EvolutionConfig(arena="easy", generations=3, mu=2, lam=5, steps=250, seed=7, archive_epochs=1)


def _run(tmp_path, name, executor):
    with executor as ex:
        r = run_evolution(CFG, tmp_path / name, executor=ex, progress=False)
    return (tmp_path / name / "log.csv").read_bytes(), r


def test_process_pool_matches_in_process_run(tmp_path):
    log_local, local = _run(tmp_path, "local", LocalExecutor())
    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    assert log_local == log_pool
    np.testing.assert_array_equal(local.best_genomes, pool.best_genomes)
    np.testing.assert_array_equal(load_archive(local.archive_path).sensors, load_archive(pool.archive_path).sensors)


def test_dask_local_cluster_matches_process_pool(tmp_path):

    log_pool, pool = _run(tmp_path, "pool", ProcessExecutor(workers=2))
    log_dask, dask = _run(tmp_path, "dask", DaskExecutor(workers=2, processes=True))
    assert log_pool == log_dask
    np.testing.assert_array_equal(pool.best_genomes, dask.best_genomes)
    np.testing.assert_array_equal(load_archive(pool.archive_path).motors, load_archive(dask.archive_path).motors)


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
