"""Phase 2 (the paper's §3.2–3.3): the EvITE controller, initialised from an archive (EvITE) or empty (IM),
exploring an arena; and the binary's counterpart, a table file run in the simulator."""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path

import numpy as np

from evite import _core, arenas, tables
from evite.methods import MethodContext, start
from evite.methods.evite_controller import fill_from_archive, make_controller  # noqa: F401  (this module's API too)
from evite.methods.start import naming
from evite.outputs import check_out, prepare_out, write_text
from evite.params import cpp_values, to_toml
from evite.phase2.discretise import ensure_discretisation
from evite.progress import bar
from evite.target import parse_target


def method_controller(config, method: str, *, arena: _core.Arena, phase1: str | os.PathLike, run: int, run_seed: int,
                      disc=None):
    """The controller a method starts a run with: its factory given the run's context (evite.methods), from a
    phase-1 run directory and its discretisation (a Discretisation, or the file it is read from when the factory
    asks for it).

    Raises:
        ValueError: naming the method: it is not found, its factory raised, or it returned no controller.
    """
    return start(MethodContext(method=method, arena=arena, config=config, run=run, run_seed=run_seed,
                               phase1_dir=Path(phase1), discretisation_source=disc))


def world_options(sim) -> dict:
    """The keyword arguments of ``_core.simulate`` that the tree's ``sim`` section sets: the world's options."""
    return cpp_values(sim, "world")


def run_controller(arena: _core.Arena, controller, *, epochs: int, steps: int, seed: int, snapshot_epoch: int | None = None,
                   world: dict | None = None, on_epoch=None, method: str | None = None) -> dict:
    """E epochs × T steps of one robot in C++ (EvITE / IM controller, a network, or a Python controller); see
    ``_core.simulate`` (``on_epoch``, called after each epoch, e.g. a progress bar's update). With ``method``, a
    Python controller's error or wheels the robot cannot take are a ValueError naming it (evite.methods.start)."""
    with naming(method, controller) if method else contextlib.nullcontext():
        return _core.simulate(arena, controller, epochs=epochs, steps=steps, seed=seed,
                              snapshot_epoch=snapshot_epoch or 0, on_epoch=on_epoch, **(world or {}))


def write_table_file(controller: _core.Controller, path: str | os.PathLike) -> Path:
    """The controller's discretisation and tables as a table file (docs/table-format.md), written atomically.

    Python writes every table file of the pipeline (``evite.tables``); the C++ reader loads it.
    """
    path = Path(path)
    tables.write_tables(path, tables.from_controller(controller))
    return path


def load_table_file(path: str | os.PathLike, *, run_seed: int) -> _core.Controller:
    """A controller from a table file (the C++ reader), seeded as the standalone binary seeds it.

    Raises:
        FileNotFoundError: no such file.
        ValueError: the file is refused, naming it and the reason.
    """
    return tables.read_controller(path, seed=_core.controller_seed(run_seed))


def run_table_file(table: str | os.PathLike, arena: _core.Arena, *, epochs: int, steps: int, seed: int,
                   world: dict | None = None) -> dict:
    """What ``evite-controller sim --table FILE --arena A --epochs E --steps T --seed S`` computes; ``world``, the
    world options (``sim.time_step`` etc.) the binary takes as flags (``--time-step``)."""
    return run_controller(arena, load_table_file(table, run_seed=seed), epochs=epochs, steps=steps, seed=seed,
                          world=world)


def run_explore(config, phase1: str | os.PathLike, out: str | os.PathLike, *, force: bool = False,
                progress: bool = False) -> dict:
    """One run of ``config.experiment.methods[0]`` in ``config.experiment.arenas[0]`` from a phase-1 run directory,
    into ``out``: config.toml (which reruns it), epochs.csv, summary.json and, for a method whose controller is the
    EvITE controller (IM, EvITE), the table files as the run began and as it ended. ``out`` is checked before the discretisation (cached beside the phase-1 run) is
    made, and written only once it is known to fit ``clusters.target``. Returns the summary.

    Raises:
        ValueError: ``out`` is refused (see ``evite.outputs.check_out``), or the tables do not fit the target.
    """
    check_out(out, force=force)
    p1, out = Path(phase1), Path(out)
    method, arena_name = config.experiment.methods[0], config.experiment.arenas[0]
    epochs, steps, seed = config.experiment.epochs, config.sim.steps, config.seed
    arena = arenas.load(arena_name)
    disc_path, disc = ensure_discretisation(p1, config, progress=progress)
    parse_target(config.clusters.target).check_table(disc.n_s, disc.n_a, config.phase2.lam, config.phase2.mu)
    prepare_out(out, force=force)
    write_text(out / "config.toml", to_toml(config, title=f"explore: {method} in {arena_name}", facts={
        "phase1_dir": str(p1.resolve()), "discretisation": str(disc_path.resolve()), "n_s": disc.n_s, "n_a": disc.n_a}))
    controller = method_controller(config, method, arena=arena, phase1=p1, run=0, run_seed=seed, disc=disc)
    learns = isinstance(controller, _core.Controller)  # the EvITE controller's tables are written
    if learns:
        write_table_file(controller, out / "tables-initial.evtab")
    with bar(f"{method} in {arena.name}", epochs, unit="epoch", enabled=progress) as b:
        r = run_controller(arena, controller, epochs=epochs, steps=steps, seed=seed, world=world_options(config.sim),
                           on_epoch=b.update if progress else None, method=method)
    lines = ["epoch,p1,p2,collisions,babbling,curious,exploratory"]
    lines += [f"{e},{r['p1'][e]},{r['p2'][e]},{r['collisions'][e]},{','.join(str(x) for x in r['modes'][e])}"
              for e in range(epochs)]
    write_text(out / "epochs.csv", "\n".join(lines) + "\n")
    if learns:
        write_table_file(controller, out / "tables.evtab")
    summary = {"method": method, "arena": arena.name, "seed": seed, "epochs": epochs, "steps": steps,
               "p1_mean": float(np.mean(r["p1"])), "p1_median": float(np.median(r["p1"])), "p2_mean": float(np.mean(r["p2"])),
               "collisions_mean": float(np.mean(r["collisions"])), "target": config.clusters.target,
               "n_s": disc.n_s, "n_a": disc.n_a,
               "eps_sensor": disc.eps_sensor, "eps_motor": disc.eps_motor}
    write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    return summary
