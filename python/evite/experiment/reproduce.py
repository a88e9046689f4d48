"""The paper's experiment (its §4; docs/experiment.md): phase 1, then every (arena, method, run), then its tables and figures.

Each finished piece is written atomically where a rerun with ``resume`` finds
it: phase-1 runs resume from their checkpoints, discretisations and run
results are reused, so a killed reproduction ends with the results of an
uninterrupted one. What runs is planned in ``plan``, run in ``schedule`` (one
run in ``one_run``) and read back and reported in ``results``.
"""

from __future__ import annotations

import time
from pathlib import Path

from evite.experiment import report
from evite.experiment.over_time import epoch_rows
from evite.experiment.plan import check_reproduction
from evite.experiment.results import write_sweep
from evite.experiment.schedule import run_stages
from evite.outputs import clean_stale_temporaries, folder_lock, write_text
from evite.params import Config, to_toml


def reproduce(config: Config, out, *, executor, resume: bool = False, progress: bool = True,
              phase1_root=None, references_root=None, replay_pages: bool = False) -> dict:
    """Runs the whole reproduction into ``out``; returns the written report's paths and the wall time.

    ``phase1_root`` (default ``out``) is where the phase-1 runs live: a sweep of
    phase-2 parameters shares them. ``references_root`` (default: none) is where
    the reference runs (``layout.is_reference``) are shared: a screen or a sweep runs
    each once for all its readings (``one_run.reference_key``). With ``replay_pages``, the report is followed by
    ``replay-ARENA.html`` per arena: the first run of every method at the last
    epoch, each replay checked against its run file (docs/replay.md). ``progress`` shows the stages' bars; the
    stages run the same way with or without them (``schedule``).

    Raises:
        ValueError: ``out`` holds another reproduction's config (or any, without ``resume``).
    """
    t0 = time.perf_counter()
    out = Path(out)
    phase1_root = Path(phase1_root) if phase1_root is not None else out
    p1, finished = check_reproduction(config, out, resume=resume, phase1_root=phase1_root)
    # one writer per output folder; a resumed run first drops a killed writer's temporaries
    with folder_lock(out, "evite reproduce"):
        if resume:
            clean_stale_temporaries(out)
        write_text(out / "config.toml", to_toml(config, title="reproduction"))
        return run_stages(config, out, p1, finished, executor=executor, progress=progress, phase1_root=phase1_root,
                          references_root=references_root, replay_pages=replay_pages, t0=t0)


def sweep(name: str, values: list, configs: list[Config], out, *, executor, progress: bool = True) -> str:
    """A reproduction per value of the field `name` (configs[k] is the tree with values[k]) into ``out/LABEL=VALUE``,
    each resuming what a previous sweep into ``out`` left and sharing the phase-1 runs and the reference runs of
    ``out`` (out/phase1, out/references); writes sweep.csv and sweep.md, and sweep-epochs.csv and .md (p1 since the
    run began after given epochs, EvITE against IM: evite.experiment.over_time); returns sweep.md."""
    out = Path(out)
    label = name.rsplit(".", 1)[-1]
    rows, over_time = [], []
    for v, config in zip(values, configs):
        r = reproduce(config, out / f"{label}={v}", executor=executor, resume=True, progress=progress, phase1_root=out,
                      references_root=out / "references")
        rows += report.sweep_rows(name, v, r["results"])
        over_time += epoch_rows(name, v, r["results"])
    return write_sweep(name, rows, over_time, out)
