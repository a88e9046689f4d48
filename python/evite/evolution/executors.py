"""Where rollouts run: in this process, a local process pool, or Dask.

Every executor rolls out genome k with seed k in a fresh world, so results do
not depend on which worker ran which genome, nor on how many there are. The
genomes are split into contiguous chunks, one task per chunk, and the results
are put back in genome order. The fitness (ε-clustering) is not computed
here: it needs every trajectory in order, in the calling process.
"""

from __future__ import annotations

import abc
import dataclasses
import functools
import os
from concurrent.futures import ProcessPoolExecutor, as_completed

import multiprocessing

import numpy as np


@dataclasses.dataclass(frozen=True)
class RolloutSpec:
    """What a rollout needs besides genomes and seeds.

    Attributes:
        arena_text: the arena file's text (so remote workers need no files).
        arena_source: the file it came from, for error messages.
        epochs: epochs per genome.
        steps: steps per epoch.
        motor_noise: std of each wheel speed, fraction of the command.
        ir_noise_scale: multiplies the IR noise fractions.
    """

    arena_text: str
    arena_source: str
    epochs: int = 1
    steps: int = 2000
    motor_noise: float = 0.05
    ir_noise_scale: float = 1.0


@dataclasses.dataclass
class Rollouts:
    """Trajectories of N genomes: sensors (N, E, T, 8) raw IR, motors (N, E, T, 2)
    steps/s, collisions (N, E) steps in contact."""

    sensors: np.ndarray
    motors: np.ndarray
    collisions: np.ndarray


@functools.lru_cache(maxsize=8)
def _arena(text: str, source: str):
    from evite import _core

    return _core.parse_arena(text, source)


def rollout_chunk(spec: RolloutSpec, genomes: np.ndarray, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rolls out a chunk of genomes (n, P) with seeds (n,) (runs in a worker)."""
    from evite import _core

    r = _core.rollout_genomes(
        _arena(spec.arena_text, spec.arena_source),
        np.ascontiguousarray(genomes, np.float32),
        np.ascontiguousarray(seeds, np.uint64),
        epochs=spec.epochs,
        steps=spec.steps,
        motor_noise=spec.motor_noise,
        ir_noise_scale=spec.ir_noise_scale,
    )
    return r["sensors"], r["motors"], r["collisions"]


def _chunks(n: int, parts: int) -> list[slice]:
    parts = max(1, min(parts, n))
    bounds = np.linspace(0, n, parts + 1).round().astype(int)
    return [slice(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]


def _check(genomes: np.ndarray, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    genomes = np.ascontiguousarray(genomes, np.float32)
    seeds = np.ascontiguousarray(seeds, np.uint64)
    if genomes.ndim != 2:
        raise ValueError(f"genomes must have shape (N, P), got {genomes.shape}")
    if seeds.shape != (len(genomes),):
        raise ValueError(f"seeds must have shape ({len(genomes)},) to match genomes, got {seeds.shape}")
    return genomes, seeds


def _join(parts) -> Rollouts:
    s, m, c = zip(*parts)
    return Rollouts(np.concatenate(s), np.concatenate(m), np.concatenate(c))


class Executor(abc.ABC):
    """The interface: rollout(spec, genomes, seeds) -> Rollouts; map_unordered(fn, items); close()."""

    kind = "abstract"
    workers = 1

    @abc.abstractmethod
    def rollout(self, spec: RolloutSpec, genomes: np.ndarray, seeds: np.ndarray) -> Rollouts:
        """Trajectories of genome k in a fresh world seeded with seeds[k], in genome order."""

    @abc.abstractmethod
    def map_unordered(self, fn, items):
        """Yields fn(item) for every item, in the order they finish (fn and items must pickle)."""

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class LocalExecutor(Executor):
    """Runs every rollout in the calling process."""

    kind = "local"

    def rollout(self, spec, genomes, seeds):
        genomes, seeds = _check(genomes, seeds)
        return _join([rollout_chunk(spec, genomes, seeds)])

    def map_unordered(self, fn, items):
        for item in items:
            yield fn(item)


class ProcessExecutor(Executor):
    """A local pool of worker processes (forkserver start method).

    Args:
        workers: processes; os.cpu_count() if None. With 1 it runs in-process.
    """

    kind = "process"

    def __init__(self, *, workers: int | None = None):
        workers = (os.cpu_count() or 1) if workers is None else int(workers)
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self._pool = None
        if workers > 1:
            methods = multiprocessing.get_all_start_methods()
            ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
            self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)

    def rollout(self, spec, genomes, seeds):
        genomes, seeds = _check(genomes, seeds)
        if self._pool is None:
            return _join([rollout_chunk(spec, genomes, seeds)])
        # two chunks per worker: a worker done early takes another, so uneven genomes balance out
        futures = [self._pool.submit(rollout_chunk, spec, genomes[s], seeds[s])
                   for s in _chunks(len(genomes), 2 * self.workers)]
        return _join([f.result() for f in futures])

    def map_unordered(self, fn, items):
        if self._pool is None:
            for item in items:
                yield fn(item)
            return
        futures = [self._pool.submit(fn, item) for item in items]
        for f in as_completed(futures):
            yield f.result()

    def close(self):
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None


class DaskExecutor(Executor):
    """Dask distributed: joins a scheduler, or starts a LocalCluster.

    Args:
        scheduler: address such as ``tcp://HOST:8786``; None starts a LocalCluster.
        workers: LocalCluster workers (os.cpu_count() if None); for a joined
            cluster, the number of chunks per call (its total threads if None).
        processes: LocalCluster workers as processes (True) or threads.
    """

    kind = "dask"

    def __init__(self, *, scheduler: str | None = None, workers: int | None = None, processes: bool = True):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise ValueError("the dask executor needs dask[distributed]: pip install 'evite[dask]'") from None
        self._cluster = None
        if scheduler:
            try:
                self._client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as e:
                raise ValueError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
            n = sum(self._client.nthreads().values())
            self.workers = int(workers) if workers else max(1, n)
        else:
            n = (os.cpu_count() or 1) if workers is None else int(workers)
            if n < 1:
                raise ValueError(f"workers must be >= 1, got {n}")
            self._cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=processes,
                                         dashboard_address=None)
            self._client = Client(self._cluster)
            self.workers = n

    def rollout(self, spec, genomes, seeds):
        genomes, seeds = _check(genomes, seeds)
        futures = [self._client.submit(rollout_chunk, spec, genomes[s], seeds[s], pure=False)
                   for s in _chunks(len(genomes), self.workers)]
        return _join(self._client.gather(futures))

    def map_unordered(self, fn, items):
        from dask.distributed import as_completed as dask_completed

        futures = [self._client.submit(fn, item, pure=False) for item in items]
        for f in dask_completed(futures):
            yield f.result()

    def close(self):
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_executor(kind: str = "process", *, workers: int | None = None, scheduler: str | None = None) -> Executor:
    """An executor by name: ``local``, ``process`` (default) or ``dask``."""
    if scheduler and kind != "dask":
        raise ValueError("--scheduler needs --executor dask")
    if kind == "local":
        return LocalExecutor()
    if kind == "process":
        return ProcessExecutor(workers=workers)
    if kind == "dask":
        return DaskExecutor(scheduler=scheduler, workers=workers)
    raise ValueError(f"unknown executor '{kind}': choose process, dask or local")
