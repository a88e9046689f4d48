"""What ``evite replay`` reruns (docs/replay.md): a recorded run rebuilt as it was made, rerun up to one epoch with
every step kept, and checked against its record.

A run is deterministic: its world seed, its controller and its options rebuild it. The EvITE controller (EvITE
and IM) goes on learning across epochs, so epoch E is reached by rerunning epochs 0 to E; only E is recorded.
The replayed epoch's p1, p2 and collisions must equal those the run file recorded: a replay is also a check
that the folder's files, and this build, still make the run.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np

from evite import _core, arenas
from evite.experiment.layout import (CONFIG_REMEDY, arena_name, is_reference, methods_in, phase1_on_target,
                                     phase1_runs, read_run_file, result_path, run_seed)
from evite.experiment.report import method_label
from evite.methods.start import naming
from evite.params import Config, read_facts, read_folder_config
from evite.phase2.discretise import discretisation_path
from evite.phase2.explore import load_table_file, method_controller, world_options
from evite.readback import Array, BadFile
from evite.tables import read_tables
from evite.testpoints import reach
from evite.viewer import panel_data, write_page


@dataclasses.dataclass(frozen=True)
class RunSource:
    """How to rebuild one recorded run: plain values only, so that it crosses into a worker process.

    Attributes:
        label: what the page calls it ("EvITE", "table tables.evtab").
        method: the method (reproduce's keys), or ``"table"`` for a table file.
        arena: the arena's name or file.
        seed: the world's seed (the controller's comes from it, as in the run).
        steps: control steps per epoch.
        epochs: epochs the run recorded (None: a table file, any epoch).
        world: ``_core.simulate``'s world options.
        config: the run's tree as a dict (its phase2 section builds the EvITE controller).
        run: the run's index in its reproduction (None elsewhere).
        phase1: the phase-1 folder the method's factory reads.
        discretisation: the discretisation file it reads (None: a method that reads none, or a table file).
        table: a table file the controller is loaded from, instead.
        record: the file that recorded the run's epochs (None: nothing to check against).
        recorded: per epoch, the recorded (p1, p2, collisions).
    """

    label: str
    method: str
    arena: str
    seed: int
    steps: int
    epochs: int | None
    world: dict
    config: dict
    run: int | None = None
    phase1: str | None = None
    discretisation: str | None = None
    table: str | None = None
    record: str | None = None
    recorded: tuple = ()


@dataclasses.dataclass(frozen=True)
class Replay:
    """One epoch of a run, every step of it, as the simulator recorded it.

    Step t senses at ``start`` (t = 0) or ``poses[t - 1]``, decides, sets the wheels and moves to ``poses[t]``.

    Attributes:
        source: the run.
        epoch: the epoch replayed (0 is the first).
        start: (3,) the start pose (x m, y m, theta rad).
        poses: (T, 3) the pose after each step.
        sensors: (T, 8) the raw IR readings of each step.
        rays: (T, 8) the noise-free ray distances behind them, m.
        motors: (T, 2) the wheel speeds set, steps/s.
        decisions: (T, 3) mode, state, action (-1 where the controller has none).
        scores: (T,) the curious score of the chosen action.
        so_far: (T, 3) the epoch's p1, p2 and collisions after each step.
        start_counts: (p1, p2) of the start pose alone.
        q_rows, stay_rows: (T, n_a) Q(i, ·) and Pr(stay | i, ·) of each step's state, or None.
        lam, n_s: the EvITE controller's window length lambda and sensor clusters (Q is at most ln min(lambda,
            n_s) nats), or None.
        visits: (grid, grid) the run's cumulative visits in the epochs before this one.
        p1, p2, collisions: the epoch's.
        checked: what the replay was checked against, one line.
    """

    source: RunSource
    epoch: int
    start: np.ndarray
    poses: np.ndarray
    sensors: np.ndarray
    rays: np.ndarray
    motors: np.ndarray
    decisions: np.ndarray
    scores: np.ndarray
    so_far: np.ndarray
    start_counts: tuple
    q_rows: np.ndarray | None
    stay_rows: np.ndarray | None
    lam: int | None
    n_s: int | None
    visits: np.ndarray
    p1: int
    p2: int
    collisions: int
    checked: str


# ---------------------------------------------------------------- the runs of a folder


def _label(method: str) -> str:
    return method_label(method)


def reproduction_sources(config: Config, folder, *, arena: str | None = None, methods=None, run: int = 0,
                         phase1_root=None) -> list[RunSource]:
    """The runs ``run`` of a reproduction's methods in one arena, rebuilt as ``reproduce`` made them.

    Args:
        config: the reproduction's tree.
        folder: the reproduction's folder (its ``runs/`` hold the run files).
        arena: the arena's name as the folder names it (default: the config's first).
        methods: the methods (default: every method run in the arena), in the given order.
        run: the run index.
        phase1_root: where its phase-1 runs live (default: ``folder``; a sweep's shared ones are above it).

    Raises:
        ValueError: an arena, method or run the reproduction does not have.
        FileNotFoundError: a run file or phase-1 file is missing.
    """
    folder = Path(folder)
    names = {arena_name(a): a for a in config.experiment.arenas}
    if arena is None:
        arena = next(iter(names))
    if arena not in names:
        raise ValueError(f"--arenas {arena}: {folder} has arenas {', '.join(names)}")
    arena_entry = names[arena]
    have = methods_in(config, arena_entry)
    methods = tuple(methods) if methods else have
    for m in methods:
        if m not in have:
            raise ValueError(f"--method {m}: {folder} ran {', '.join(have)} in {arena}")
    if not 0 <= run < config.experiment.runs:
        raise ValueError(f"--run {run}: {folder} has runs 0 to {config.experiment.runs - 1}")
    p1_runs = phase1_runs(config, Path(phase1_root) if phase1_root is not None else folder)
    shared = config.experiment.phase1_runs == "shared"
    tree = config.to_dict()
    out = []
    for m in methods:
        path = result_path(folder, arena_entry, m, run)
        recorded = _read_run_file(path, config)
        source_arena = arena if phase1_on_target(m) else arena_name(config.phase1.arena)
        p1_dir, p1_config = p1_runs[(source_arena, None if shared else run)]
        disc = None
        if not is_reference(m):
            disc = discretisation_path(p1_dir, p1_config)
            if not disc.is_file():
                raise FileNotFoundError(f"{disc}: no such discretisation: the phase-1 archive in {p1_dir} is not the "
                                        f"one the run read, or the reproduction is not finished")
        out.append(RunSource(label=_label(m), method=m, arena=arena_entry, seed=run_seed(config, arena, m, run),
                             steps=config.sim.steps, epochs=config.experiment.epochs, world=world_options(config.sim),
                             config=tree, run=run, phase1=str(p1_dir), discretisation=str(disc) if disc else None,
                             record=str(path), recorded=recorded))
    return out


def _read_run_file(path: Path, config: Config) -> tuple:
    """The recorded (p1, p2, collisions) of each epoch of a reproduction's run file, checked to be a run of the
    reproduction's config (``layout.read_run_file``)."""
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such run file: the reproduction is not finished")
    z = read_run_file(path, {k: Array("int", ("E",)) for k in ("p1", "p2", "collisions")}, config=config)
    return tuple(zip(z["p1"].tolist(), z["p2"].tolist(), z["collisions"].tolist()))


def explore_again(folder: Path) -> str:
    """What to do about a bad file of an explore folder: run it again, from its own config."""
    return f"run the explore again (evite explore --config {folder / 'config.toml'} --out {folder} --force)"


def explore_source(folder) -> RunSource:
    """The run of an ``evite explore`` folder: its config, its initial tables (EvITE, IM) or its phase 1 and
    discretisation, and the p1, p2 and collisions its ``epochs.csv`` recorded.

    Raises:
        FileNotFoundError: a file the run needs is missing.
    """
    folder = Path(folder)
    config = read_folder_config(folder / "config.toml", todo=explore_again(folder))
    facts = read_facts(folder / "config.toml")
    if "phase1_dir" not in facts:  # the facts close the file: one cut short lacks them
        raise BadFile(folder / "config.toml", "lists no phase1_dir in its [run] facts: cut short, or not an explore "
                                              "run's", explore_again(folder))
    method, arena = config.experiment.methods[0], config.experiment.arenas[0]
    # a run whose controller was the EvITE controller starts again from the tables it began with; any other from its
    # method's factory, reading the run's phase 1 and discretisation
    table = folder / "tables-initial.evtab"
    phase1 = facts.get("phase1_dir")
    if table.is_file():
        try:
            read_tables(table)  # the C++ reader checks every byte
        except ValueError as e:
            raise BadFile(table, str(e).removeprefix(f"{table}: "), explore_again(folder)) from None
    record = folder / "epochs.csv"
    return RunSource(label=_label(method), method=method, arena=arena, seed=config.seed, steps=config.sim.steps,
                     epochs=config.experiment.epochs, world=world_options(config.sim), config=config.to_dict(),
                     phase1=phase1, discretisation=facts.get("discretisation"),
                     table=str(table) if table.is_file() else None, record=str(record),
                     recorded=_read_epochs_csv(record, config.experiment.epochs, explore_again(folder)))


def _read_epochs_csv(path: Path, epochs: int, todo: str) -> tuple:
    """The (p1, p2, collisions) of each of the ``epochs`` epochs of an explore folder's epochs.csv."""
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file: the explore run is not finished")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        recorded = tuple((int(r["p1"]), int(r["p2"]), int(r["collisions"])) for r in rows)
    except (KeyError, TypeError, ValueError, UnicodeDecodeError):
        raise BadFile(path, "not an explore run's epochs.csv (columns epoch, p1, p2, collisions, ...)", todo) from None
    if len(recorded) != epochs:
        raise BadFile(path, f"records {len(recorded)} epochs of the run's {epochs}: cut short, or another run's", todo)
    return recorded


def table_source(table, *, arena: str, seed: int, steps: int) -> RunSource:
    """A table file run in an arena, as ``evite-controller sim --table FILE --arena A --seed S --steps T`` runs it:
    the default world, no record to check against."""
    table = Path(table)
    if not table.is_file():
        raise FileNotFoundError(f"{table}: no such table file")
    arenas.load_closed(arena)
    return RunSource(label=f"table {table.name}", method="table", arena=arena, seed=seed, steps=steps, epochs=None,
                     world={}, config=Config().to_dict(), table=str(table))


def sources_of(path, *, arena: str | None = None, methods=None, run: int = 0, seed: int | None = None,
               steps: int | None = None) -> list[RunSource]:
    """The runs that ``evite replay PATH`` shows: of a reproduction folder (``arena``, ``methods``, ``run``), of an
    explore folder, or of a table file (``arena``, ``seed``, ``steps``).

    Raises:
        ValueError: an option that does not fit the kind of PATH, or a PATH of no known kind.
        FileNotFoundError: no such PATH, or a file it needs is missing.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such run folder or table file")
    if path.is_file():
        if methods:
            raise ValueError(f"{path}: a table file is one controller: --method is for a reproduction folder")
        if arena is None:
            raise ValueError(f"{path}: a table file runs in an arena: give --arenas")
        d = Config()
        return [table_source(path, arena=arena, seed=d.seed if seed is None else seed,
                             steps=d.sim.steps if steps is None else steps)]
    if seed is not None or steps is not None:
        raise ValueError(f"{path}: --seed and --steps are for a table file: a run folder's config gives them")
    if (path / "epochs.csv").is_file() or (path / "summary.json").is_file():
        if methods or arena is not None or run:
            raise ValueError(f"{path}: an explore folder is one run: --method, --arenas and --run are for a "
                             f"reproduction folder")
        return [explore_source(path)]
    if (path / "runs").is_dir():
        config = read_folder_config(path / "config.toml", todo=CONFIG_REMEDY)
        # a sweep's reproductions share the phase-1 runs of the folder above them
        root = path if (path / "phase1").is_dir() or not (path.parent / "phase1").is_dir() else path.parent
        return reproduction_sources(config, path, arena=arena, methods=methods, run=run, phase1_root=root)
    raise ValueError(f"{path}: neither a reproduction folder (runs/), an explore folder (epochs.csv) nor a table file")


# ---------------------------------------------------------------- the rerun


def build_controller(source: RunSource):
    """The source's controller as its run began."""
    if source.table is not None:
        return load_table_file(source.table, run_seed=source.seed)
    return method_controller(Config().with_values(source.config), source.method, arena=arenas.load(source.arena),
                             phase1=source.phase1, run=source.run or 0, run_seed=source.seed,
                             disc=source.discretisation)


def replay(source: RunSource, epoch: int, *, on_epoch=None) -> Replay:
    """Reruns ``source`` up to ``epoch`` (epochs 0 to ``epoch``, as the run ran them) and records that epoch
    (``on_epoch``, called after each epoch, e.g. a progress bar's update).

    Raises:
        ValueError: an epoch the run does not have, or a replay whose p1, p2 or collisions differ from the record
            (naming the record, both sets of values and the epoch).
    """
    if epoch < 0 or (source.epochs is not None and epoch >= source.epochs):
        last = f"0 to {source.epochs - 1}" if source.epochs is not None else "from 0 on"
        raise ValueError(f"--epoch {epoch}: {source.record or source.label} has epochs {last}")
    arena = arenas.load(source.arena)
    controller = build_controller(source)
    # the visit map under the page is that of the epochs before this one (snapshot_epoch reads it, changing nothing)
    with naming(source.method, controller):
        r = _core.simulate(arena, controller, epochs=epoch + 1, steps=source.steps, seed=source.seed, record=True,
                           record_from=epoch, snapshot_epoch=epoch, on_epoch=on_epoch, **source.world)
    got = (int(r["p1"][epoch]), int(r["p2"][epoch]), int(r["collisions"][epoch]))
    checked = "no record to check against (a table file)"
    if source.record is not None:
        if epoch >= len(source.recorded):
            raise ValueError(f"{source.record}: records {len(source.recorded)} epochs, not epoch {epoch}")
        want = tuple(int(x) for x in source.recorded[epoch])
        if got != want:
            raise ValueError(f"{source.record}: epoch {epoch} of {source.label} replays as p1 {got[0]}, p2 {got[1]}, "
                             f"collisions {got[2]}, but the run recorded p1 {want[0]}, p2 {want[1]}, collisions "
                             f"{want[2]}: the run's files, or this build, changed since the run")
        checked = f"p1, p2 and collisions equal those {source.record} recorded"
    s = arena.start
    cov = _core.Coverage(arena)
    cov.begin_epoch(s.x, s.y)
    learns = "q_rows" in r
    return Replay(source=source, epoch=epoch, start=np.array([s.x, s.y, s.theta], np.float32), poses=r["poses"][0],
                  sensors=r["sensors"][0], rays=r["rays"][0], motors=r["motors"][0], decisions=r["decision_steps"][0],
                  scores=r["scores"][0], so_far=r["so_far"][0], start_counts=(cov.p1, cov.p2),
                  q_rows=r["q_rows"][0] if learns else None, stay_rows=r["stay_rows"][0] if learns else None,
                  lam=controller.params["lam"] if learns else None,
                  n_s=controller.n_sensor_clusters if learns else None,
                  visits=r["cumulative_snapshot"] if epoch else np.zeros_like(r["cumulative"]),
                  p1=got[0], p2=got[1], collisions=got[2], checked=checked)


# ---------------------------------------------------------------- the pages of a reproduction


def replay_panel(item) -> tuple:
    """One (key, source, epoch) replayed into its page panel, for an executor: returns (key, panel data)."""
    key, source, epoch = item
    reach(f"replay:{key[0]}:{source.method}")
    return key, panel_data(replay(source, epoch))


def reproduction_pages(config: Config, out, *, executor, phase1_root=None, run: int = 0) -> dict:
    """``replay-ARENA.html`` in ``out`` for each arena of a finished reproduction: run ``run`` of every method at the
    last epoch, side by side. Returns {file name: path}.

    Raises:
        ValueError: a run whose replay differs from its run file.
    """
    out = Path(out)
    epoch = config.experiment.epochs - 1
    items = []
    for a in config.experiment.arenas:
        for k, source in enumerate(reproduction_sources(config, out, arena=arena_name(a), run=run,
                                                        phase1_root=phase1_root)):
            items.append(((arena_name(a), k), source, epoch))
    panels = dict(executor.map_unordered(replay_panel, items))
    written = {}
    for a in dict.fromkeys(key[0] for key, _, _ in items):
        name = f"replay-{a}.html"
        ordered = [panels[key] for key, _, _ in items if key[0] == a]
        written[name] = write_page(ordered, out / name, note=f"Run {run} of every method at the last epoch of {out}; "
                                   f"evite replay {out} --arenas {a} --epoch E --out PAGE shows any other epoch.")
    return written
