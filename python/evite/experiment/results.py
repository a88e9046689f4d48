"""What a reproduction's run files give: each read and checked, its result under any coverage measure, the report
written from them (Table 1, stats.md, Fig. 2, Fig. 3, measures.md; ``evite report``), and a sweep's tables."""

from __future__ import annotations

from pathlib import Path

from evite import arenas
from evite.experiment import report
from evite.experiment.layout import (CONFIG_REMEDY, COUNT_ARRAYS, MEASURES, RUN_KEYS, RUN_OPTIONAL, arena_name,
                                     phase1_runs, read_run_file, result_paths)
from evite.experiment.mechanism import Motion
from evite.experiment.over_time import epochs_csv, epochs_markdown
from evite.experiment.phase1_outcomes import write_phase1
from evite.outputs import folder_lock, write_files
from evite.params import Config, read_folder_config
from evite.readback import Array


def read_result(path: Path, config: Config | None = None):
    """Every array of a run file, each checked, and with ``config`` that the config made it
    (``layout.read_run_file``); a measure's counts may be missing (a file written before the measure)."""
    counts = {k: Array("int", ("E",)) for k in COUNT_ARRAYS}
    return read_run_file(path, {**counts, **RUN_KEYS}, config=config,
                         optional=(*(k for k in COUNT_ARRAYS if k != "p1_run"), *RUN_OPTIONAL))


def load_result(path: Path, measure: str, *, config: Config | None = None) -> report.RunResult:
    """A run's result, its p1 and p2 by the given coverage measure (experiment.measure); with ``config``, checked
    to be a run of that config (evite.readback.BadFile otherwise)."""
    return _result_under(read_result(path, config), path, measure)


def _result_under(z, path: Path, measure: str) -> report.RunResult:
    """A run file's arrays (read_result) as its result under a measure."""
    k1, k2 = MEASURES[measure]
    if k1 not in z.files or k2 not in z.files:
        raise ValueError(f"{path}: written before the {measure} measure was recorded: rerun it")
    return report.RunResult(arena=str(z["arena"]), method=str(z["method"]), run=int(z["run"]), p1=z[k1], p2=z[k2],
                            collisions=z["collisions"], visits_early=z["visits_early"], visits_all=z["visits_all"],
                            n_s=int(z["n_s"]), n_a=int(z["n_a"]), modes=z["modes"], measure=measure,
                            p1_run=z["p1_run"], motion=Motion.from_result_file(z))


def load_measures(config: Config, out: Path) -> dict[str, list[report.RunResult]]:
    """Every run file of a reproduction under every coverage measure: {measure: its results, in the report's order}.

    Raises:
        FileNotFoundError: a run file is missing (the reproduction is not finished).
    """
    files = result_paths(config, out)
    missing = [p for p in files if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"{out}: {len(missing)} of {len(files)} run files are missing (first: {missing[0]}); "
                                f"finish the reproduction with evite reproduce --config {out / 'config.toml'} "
                                f"--out {out} --resume")
    read = [(read_result(p, config), p) for p in files]  # each file read and checked once
    return {m: [_result_under(z, p, m) for z, p in read] for m in report.MEASURE_ORDER}


def write_report(config: Config, out: Path, *, measure: str | None = None, dest: Path | None = None,
                 by_measure: dict | None = None):
    """Table 1, stats.md (with the mechanism table), Fig. 2 and Fig. 3 of a reproduction's run files, under a
    coverage measure (default: the config's), into ``dest`` (default: ``out``); and measures.md beside them:
    p1 and p2 under every measure. ``by_measure`` is :func:`load_measures` of ``out`` when the caller has read it.
    Returns (paths, the results under the measure).

    Raises:
        FileNotFoundError: a run file is missing (the reproduction is not finished).
    """
    out = Path(out)
    dest = Path(dest) if dest is not None else out
    measure = measure or config.experiment.measure
    by_measure = by_measure or load_measures(config, out)
    results = by_measure[measure]
    files = report.report_files(results, early_epoch=config.experiment.snapshot(), steps=config.sim.steps,
                                arenas={arena_name(a): arenas.load(a) for a in config.experiment.arenas})
    files["measures.md"] = report.measures_markdown(by_measure)
    return write_files(dest, files), results


def report_folder(folder, *, measure: str | None = None, out=None) -> list[Path]:
    """What ``evite report`` does: the report of a finished reproduction folder under one measure (``None``: the
    config's) or ``"all"``, with its phase1.md when the folder holds its phase-1 runs; returns the folders written. The config's measure rewrites the folder's own report,
    another goes to ``FOLDER/measure-NAME/`` unless ``out`` is given.

    Raises:
        FileNotFoundError: no config.toml, or run files missing.
        ValueError: ``out`` with ``"all"``.
    """
    folder = Path(folder)
    config = read_folder_config(folder / "config.toml", todo=CONFIG_REMEDY)
    if measure == "all":
        if out is not None:
            raise ValueError("--out takes one measure: with --measure all each goes to DIR/measure-NAME/")
        wanted = list(report.MEASURE_ORDER)
    else:
        wanted = [measure or config.experiment.measure]
    written = []
    with folder_lock(folder, "evite report"):
        by_measure = load_measures(config, folder)  # read once, whatever the measures written
        for m in wanted:
            dest = Path(out) if out is not None else (folder if m == config.experiment.measure
                                                       else folder / f"measure-{m}")
            _, results = write_report(config, folder, measure=m, dest=dest, by_measure=by_measure)
            if _holds_its_phase1(config, folder):
                write_phase1(config, dest, folder, results)
            written.append(dest)
    return written


def _holds_its_phase1(config: Config, folder: Path) -> bool:
    """Whether every phase-1 run a reproduction reads is finished inside its folder (not so for a sweep's value,
    whose phase 1 the sweep shares)."""
    return all((d / "best.npz").is_file() for d, _ in phase1_runs(config, folder).values())


def write_sweep(name: str, rows: list, over_time: list, out: Path) -> str:
    """A sweep's tables into ``out``, from its values' rows (``report.sweep_rows``, ``over_time.epoch_rows``):
    sweep.csv and sweep.md, and sweep-epochs.csv and .md; returns sweep.md."""
    md = report.sweep_markdown(name, rows)
    write_files(out, {"sweep.csv": report.sweep_csv(name, rows), "sweep-epochs.csv": epochs_csv(name, over_time),
                      "sweep-epochs.md": epochs_markdown(name, over_time), "sweep.md": md})
    return md
