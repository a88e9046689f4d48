"""Where the arena of a phase-1 run is found, and the part of the tree a phase-1 run depends on.

The run's parameters are the configuration tree's (``evite.params``): the
top-level seed and the ``sim``, ``phase1`` and ``clusters`` sections.
"""

from __future__ import annotations

import hashlib

from evite.arenas import arena_path
from evite.params import Config


def phase1_key(config: Config) -> dict:
    """The fields that decide a phase-1 run's result, by dotted name, phase 1's fitness among them
    (``phase1.generations`` aside:
    a run may be resumed with more generations; ``clusters.restarts``, ``target`` and ``kmeans_input`` aside:
    phase 2's k-means uses them)."""
    skip = {"phase1.generations", "clusters.restarts", "clusters.target", "clusters.kmeans_input"}
    return {k: v for k, v in config.identity().items()
            if k.split(".")[0] in ("seed", "sim", "phase1", "clusters", "fitness") and k not in skip}


def resolve_arena(arena: str):
    """The file of an arena given by name or path (``evite.arenas.arena_path``).

    Raises:
        ValueError: the name is not a file and no ``NAME.arena`` is found.
    """
    try:
        return arena_path(arena).resolve()
    except FileNotFoundError as e:
        raise ValueError(str(e)) from None


def arena_text(arena: str) -> tuple[str, str, str]:
    """(source path, file text, SHA-256 of the text) of an arena name or path."""
    path = resolve_arena(arena)
    text = path.read_text()
    return str(path), text, hashlib.sha256(text.encode()).hexdigest()
