"""Where rollouts run: in this process, a local process pool, or Dask.

Every executor rolls out genome k with seed k in a fresh world, so results do
not depend on which worker ran which genome, nor on how many there are, and
the results come back in genome order. The fitness (ε-clustering) is not
computed here: it needs every trajectory in order, in the calling process.

Dask splits the genomes into contiguous chunks, one task per chunk.

The process pool sends each worker one task per call. The workers then take
genomes one at a time from a shared counter, so that a worker done early
takes the next genome and uneven genomes balance out without a round trip
per genome. They write the trajectories straight into one block of shared
memory that the calling process allocated: a generation's 1.6 MB of
trajectories are neither pickled nor piped (docs/evolution.md).

The workers never outlive the calling process: each watches a pipe whose
only writer is the caller, and exits when it closes, however the caller
died (kill -9 included). The shared block is then unlinked by
multiprocessing's resource tracker, which exits once the workers are gone.
Workers ignore Ctrl-C: the calling process alone reports it.
"""

from __future__ import annotations

import abc
import dataclasses
import functools
import multiprocessing
import os
import signal
import threading
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import shared_memory

import numpy as np
from tqdm import tqdm

from evite import _core


#: the C++ rollout's defaults (RolloutDef's own fields)
_ROLLOUT = _core.defaults()["rollout"]
#: wheel speeds per motor command
_MOTOR_DIM = _core.Controller.MOTOR_DIM
#: x, y, theta of a pose
_POSE_DIM = 3


@dataclasses.dataclass(frozen=True)
class RolloutSpec:
    """What a rollout needs besides genomes and seeds.

    Attributes:
        arena_text: the arena file's text (so remote workers need no files).
        arena_source: the file it came from, for error messages.
        options: the keyword arguments of ``_core.rollout_genomes``: a rollout's fields and its worlds' options by
            their C++ names (``_core.FIELDS["rollout"]`` and ``["world"]``); the C++ defaults for those it lacks.
    """

    arena_text: str
    arena_source: str
    options: dict = dataclasses.field(default_factory=dict)

    @property
    def epochs(self) -> int:
        """Epochs per genome."""
        return self.options.get("epochs", _ROLLOUT["epochs"])

    @property
    def steps(self) -> int:
        """Steps per epoch."""
        return self.options.get("steps", _ROLLOUT["steps"])

    @property
    def poses(self) -> bool:
        """Whether the rollouts keep the robot's pose after each step (a novelty fitness reads them)."""
        return bool(self.options.get("poses", False))

    def with_options(self, **changes) -> "RolloutSpec":
        """The same rollout with some options changed."""
        return dataclasses.replace(self, options={**self.options, **changes})


@dataclasses.dataclass
class Rollouts:
    """Trajectories of N genomes: sensors (N, E, T, 8) raw IR, motors (N, E, T, 2)
    steps/s, collisions (N, E) steps in contact; poses (N, E, T, 3), x m, y m, theta rad after each step, when
    the spec asks for them (None otherwise)."""

    sensors: np.ndarray
    motors: np.ndarray
    collisions: np.ndarray
    poses: np.ndarray | None = None


@functools.lru_cache(maxsize=8)
def _arena(text: str, source: str):
    return _core.parse_arena(text, source)


def rollout_chunk(spec: RolloutSpec, genomes: np.ndarray, seeds: np.ndarray) -> tuple:
    """Rolls out a chunk of genomes (n, P) with seeds (n,) (runs in a worker): sensors, motors, collisions and the
    poses (None unless the spec asks for them)."""
    r = _core.rollout_genomes(
        _arena(spec.arena_text, spec.arena_source),
        np.ascontiguousarray(genomes, np.float32),
        np.ascontiguousarray(seeds, np.uint64),
        **spec.options,
    )
    return r["sensors"], r["motors"], r["collisions"], r.get("poses")


class TrajectoryBlock:
    """The trajectories of n genomes laid out in one shared-memory block:
    sensors (n, E, T, 8) float32, then motors (n, E, T, 2) float32, then
    collisions (n, E) int64, then with ``poses`` the poses (n, E, T, 3) float32. The calling process creates it;
    workers attach by name."""

    def __init__(self, shm: shared_memory.SharedMemory, n: int, epochs: int, steps: int, poses: bool = False):
        sensor_bytes, motor_bytes = (4 * d * n * epochs * steps for d in (_core.NUM_IR, _MOTOR_DIM))
        self.sensors = np.ndarray((n, epochs, steps, _core.NUM_IR), np.float32, shm.buf, 0)
        self.motors = np.ndarray((n, epochs, steps, _MOTOR_DIM), np.float32, shm.buf, sensor_bytes)
        self.collisions = np.ndarray((n, epochs), np.int64, shm.buf, sensor_bytes + motor_bytes)
        self.poses = np.ndarray((n, epochs, steps, _POSE_DIM), np.float32, shm.buf,
                                sensor_bytes + motor_bytes + 8 * n * epochs) if poses else None

    @staticmethod
    def nbytes(n: int, epochs: int, steps: int, poses: bool = False) -> int:
        dims = _core.NUM_IR + _MOTOR_DIM + (_POSE_DIM if poses else 0)
        return 4 * dims * n * epochs * steps + 8 * n * epochs

    def release(self) -> None:
        # views first: the buffer cannot close while an array still exports it
        self.sensors = self.motors = self.collisions = self.poses = None


_attached: dict[str, shared_memory.SharedMemory] = {}


def _attach(name: str) -> shared_memory.SharedMemory:
    """A worker's handle on the calling process's block, opened once per block."""
    shm = _attached.get(name)
    if shm is None:
        for old in _attached.values():  # the caller replaced its block: drop the old one
            old.close()
        _attached.clear()
        # the pool's workers share the calling process's resource tracker, so
        # attaching registers nothing new; the caller unlinks the block
        shm = shared_memory.SharedMemory(name=name)
        _attached[name] = shm
    return shm


def rollout_from_counter(spec: RolloutSpec, genomes: np.ndarray, seeds: np.ndarray, name: str) -> int:
    """Rolls out genomes of the call, one at a time, as long as the shared
    counter hands out indices below len(genomes), into the block `name`
    (runs in a worker); returns how many it rolled out."""
    n = len(genomes)
    block = TrajectoryBlock(_attach(name), n, spec.epochs, spec.steps, spec.poses)
    done = 0
    try:
        while True:
            with _counter.get_lock():
                k = _counter.value
                _counter.value = k + 1
            if k >= n:
                return done
            s, m, c, p = rollout_chunk(spec, genomes[k:k + 1], seeds[k:k + 1])
            block.sensors[k], block.motors[k], block.collisions[k] = s[0], m[0], c[0]
            if p is not None:
                block.poses[k] = p[0]
            done += 1
    finally:
        block.release()


_counter = None  # a worker's handle on its pool's genome counter


def _exit_when_closed(lifeline) -> None:
    """Blocks until the calling process's end of the lifeline closes, then ends this worker."""
    try:
        lifeline.recv_bytes()
    except (EOFError, OSError):
        pass
    os._exit(1)


def _start_worker(counter, lifeline) -> None:
    """A worker's start: die with the calling process, leave Ctrl-C to it,
    keep the pool's genome counter (the extension is loaded with this module, before the first task needs it)."""
    global _counter
    threading.Thread(target=_exit_when_closed, args=(lifeline,), daemon=True, name="evite-lifeline").start()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _counter = counter
    # tqdm makes a process-shared lock (a named semaphore) at a process's first bar, shown or not; a worker killed
    # with its pool after an error would leave it registered, and the resource tracker would then print a "leaked
    # semaphore" warning after the error's one line. A worker's bars never show, so a thread lock serves them.
    tqdm.set_lock(threading.RLock())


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
    s, m, c, p = zip(*parts)
    return Rollouts(np.concatenate(s), np.concatenate(m), np.concatenate(c),
                    None if p[0] is None else np.concatenate(p))


class Executor(abc.ABC):
    """The interface: rollout(spec, genomes, seeds) -> Rollouts; map_unordered(fn, items); close()."""

    kind = "abstract"
    workers = 1
    #: whether tasks run in processes of their own: then this process may hand some to the workers from a thread
    #: and go on with other work, sharing no process-wide state (thread limits, imports) with them
    apart = False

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
        self.apart = workers > 1
        self._pool = None
        self._shm = None
        if workers > 1:
            methods = multiprocessing.get_all_start_methods()
            ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
            self._counter = ctx.Value("q", 0)  # the next genome of the current call, shared by the workers
            # the workers read the lifeline; only this process holds its writing end
            lifeline, self._lifeline = ctx.Pipe(duplex=False)
            self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_start_worker,
                                             initargs=(self._counter, lifeline))
            # start every worker now (each submit finding no idle worker spawns one), so that
            # the processes' start and imports are not paid inside the first rollout
            for f in [self._pool.submit(os.getpid) for _ in range(workers)]:
                f.result()

    def rollout(self, spec, genomes, seeds):
        genomes, seeds = _check(genomes, seeds)
        if self._pool is None:
            return _join([rollout_chunk(spec, genomes, seeds)])
        n = len(genomes)
        block = TrajectoryBlock(self._block(TrajectoryBlock.nbytes(n, spec.epochs, spec.steps, spec.poses)), n,
                                spec.epochs, spec.steps, spec.poses)
        try:
            # one task per worker; the workers share out the genomes through the counter
            with self._counter.get_lock():
                self._counter.value = 0
            futures = [self._pool.submit(rollout_from_counter, spec, genomes, seeds, self._shm.name)
                       for _ in range(min(self.workers, n))]
            if sum(f.result() for f in futures) != n:
                raise RuntimeError("the process pool's workers did not roll out every genome")
            # copies: the block is rewritten by the next call
            return Rollouts(block.sensors.copy(), block.motors.copy(), block.collisions.copy(),
                            None if block.poses is None else block.poses.copy())
        finally:
            block.release()

    def _block(self, nbytes: int) -> shared_memory.SharedMemory:
        """The shared block, grown (replaced) when a call needs more."""
        if self._shm is None or self._shm.size < nbytes:
            self._free_block()
            self._shm = shared_memory.SharedMemory(create=True, size=nbytes)
        return self._shm

    def _free_block(self) -> None:
        if self._shm is not None:
            self._shm.close()
            self._shm.unlink()
            self._shm = None

    def map_unordered(self, fn, items):
        if self._pool is None:
            for item in items:
                yield fn(item)
            return
        futures = [self._pool.submit(fn, item) for item in items]
        for f in as_completed(futures):
            yield f.result()

    def close(self, *, kill: bool = False):
        """Stops the workers (at once with ``kill``, else once their tasks end) and frees the shared block."""
        if self._pool is not None:
            if kill:
                for p in list((self._pool._processes or {}).values()):
                    p.kill()
                self._pool.shutdown(wait=True, cancel_futures=True)
            else:
                self._pool.shutdown()
            self._pool = None
            self._lifeline.close()
        self._free_block()

    def __exit__(self, exc_type, *exc):
        # an error or Ctrl-C in the caller: the workers' tasks are of no use any more
        self.close(kill=exc_type is not None)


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
            from dask.distributed import Client, LocalCluster  # here: an optional dependency (evite[dask])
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
        self.apart = bool(scheduler) or processes

    def rollout(self, spec, genomes, seeds):
        genomes, seeds = _check(genomes, seeds)
        futures = [self._client.submit(rollout_chunk, spec, genomes[s], seeds[s], pure=False)
                   for s in _chunks(len(genomes), self.workers)]
        return _join(self._client.gather(futures))

    def map_unordered(self, fn, items):
        from dask.distributed import as_completed as dask_completed  # here: an optional dependency

        futures = [self._client.submit(fn, item, pure=False) for item in items]
        for f in dask_completed(futures):
            yield f.result()

    def close(self):
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


def check_choice(kind: str, *, workers: int | None = None, scheduler: str | None = None) -> None:
    """Refuses, before any work, what :func:`make_executor` would refuse of its arguments (named as the flags)."""
    if kind not in ("local", "process", "dask"):
        raise ValueError(f"unknown executor '{kind}': choose process, dask or local")
    if scheduler and kind != "dask":
        raise ValueError("--scheduler needs --executor dask")
    if workers is not None and workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    cores = os.cpu_count() or 1
    if workers is not None and workers > cores and kind in ("process", "dask") and not scheduler:
        # a worker is a process of this machine: more than its cores only queue behind each other (and thousands
        # of them never start)
        raise ValueError(f"--workers {workers} is more than this machine's {cores} cores: give at most {cores}")


def make_executor(kind: str = "process", *, workers: int | None = None, scheduler: str | None = None) -> Executor:
    """An executor by name: ``local``, ``process`` (default) or ``dask``."""
    check_choice(kind, workers=workers, scheduler=scheduler)
    if kind == "local":
        return LocalExecutor()
    if kind == "process":
        return ProcessExecutor(workers=workers)
    return DaskExecutor(scheduler=scheduler, workers=workers)
