"""What a reproduction runs, decided before any of it runs: its tree and its folder checked, the phase-1 runs the
methods read, and one task per (arena, method, run) with the files it reads and writes (docs/experiment.md)."""

from __future__ import annotations

from pathlib import Path

from evite import arenas
from evite.evolution.run import finished_run
from evite.experiment.layout import CONFIG_REMEDY, arena_name, methods_in, phase1_on_target, phase1_runs
from evite.outputs import LOCK_NAME
from evite.params import Config, check_listed, read_folder_config


def check_config(config: Config) -> None:
    """Refuses a tree whose arenas are not found, not valid or not closed, before any work (naming the file)."""
    for a in (*config.experiment.arenas, config.phase1.arena):
        arenas.load_closed(a)


def check_reproduction(config: Config, out: Path, *, resume: bool, phase1_root: Path) -> tuple[dict, set]:
    """Refuses, before anything is written, what a reproduction of ``config`` into ``out`` cannot run: its arenas
    (:func:`check_config`), a folder ``out`` that holds another reproduction's config (or any, without ``resume``),
    a resumed folder that is no reproduction's, and a phase 1 of another config under ``phase1_root`` (ValueError
    each, or evite.readback.BadFile for a damaged phase-1 output). Returns the phase-1 runs it checked
    (``layout.phase1_runs``), the ones the reproduction runs, and the keys of those it found finished
    (``evolution.run.finished_run``), which the reproduction reuses."""
    check_config(config)
    cfg_path = out / "config.toml"
    if cfg_path.exists():
        if not resume:
            raise ValueError(f"{out} already holds a reproduction: add --resume to continue it, or choose another --out")
        old = read_folder_config(cfg_path, todo=CONFIG_REMEDY)
        if old != config:
            check_listed(cfg_path, old.diff(config), todo=CONFIG_REMEDY)
            raise ValueError(f"{cfg_path}: the reproduction there has another config (fields {', '.join(old.diff(config))}); "
                             f"resume it with the same options, or with --config {cfg_path}")
    elif resume and out.exists() and any(p.name != LOCK_NAME for p in out.iterdir()):
        # a reproduction's folders without their config.toml resume: every file in them is checked against the config
        if not ((out / "runs").is_dir() or (out / "phase1").is_dir()):
            raise ValueError(f"{out}: --resume but no config.toml there, nor a reproduction's runs/ or phase1/")
    p1 = phase1_runs(config, phase1_root)
    # a phase 1 of another config is refused before anything is written
    finished = {key for key, (d, c) in p1.items() if finished_run(c, d)}
    return p1, finished


def tasks(config: Config, out: Path, p1: dict, disc: dict, references=None) -> list[dict]:
    """One task per (arena, method, run), with the phase-1 folder and discretisation file it reads:
    ``p1`` is :func:`phase1_runs`'s map, ``disc`` the discretisation file of each of its keys; ``references``,
    the folder the reference runs are shared in (or None)."""
    items = []
    shared = config.experiment.phase1_runs == "shared"
    tree = config.to_dict()
    for a in config.experiment.arenas:
        for m in methods_in(config, a):
            for r in range(config.experiment.runs):
                source = arena_name(a) if phase1_on_target(m) else arena_name(config.phase1.arena)
                key = (source, None if shared else r)
                items.append({"out": str(out), "phase1": str(p1[key][0]), "config": tree, "arena": a,
                              "method": m, "run": r, "discretisation": str(disc[key]),
                              "references": str(references) if references is not None else None})
    return items
