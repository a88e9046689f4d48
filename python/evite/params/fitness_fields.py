"""Phase 1's fitness in the tree: the entropy variant ``phase1.entropy`` names (the paper's curiosity), or another
fitness of the ``evite.fitness`` group (evite.evolution.fitnesses; found here, where the tree checks it), which a ``[fitness]`` table of config.toml
names with its package, version and parameters (``fitness.name``, ``fitness.KEY``). A tree of the entropy fitness
has no such table: it is written, hashed and compared as it was before fitnesses were plug-ins."""

from __future__ import annotations

import functools

from evite import _core, plugins

#: the first part of the fitness's dotted field names, and its config.toml table
PREFIX = "fitness"
#: the entropy variants, phase1.entropy's choices (each a registered fitness of that name)
ENTROPIES = tuple(_core.OPTIONS["entropy"])
#: the entry-point group that names phase 1's fitnesses (evite.evolution.fitnesses)
GROUP = "evite.fitness"


@functools.cache
def resolve(name: str) -> plugins.Plugin:
    """The fitness a name stands for: a registered name, or ``package.module:Factory``.

    Raises:
        ValueError: one line naming the fitness (evite.plugins.find).
    """
    return plugins.find(GROUP, name, kind="fitness", field=PREFIX, argument="the run's tree", doc="docs/evolution.md")


def is_fitness_field(name) -> bool:
    return isinstance(name, str) and name.startswith(PREFIX + ".")


def key(name: str) -> str:
    """KEY of ``fitness.KEY``."""
    k = name[len(PREFIX) + 1:]
    if not k or "." in k:
        raise ValueError(f"unknown config field '{name}': a fitness's field is {PREFIX}.KEY")
    return k


def record(entropy: str, given: dict) -> tuple:
    """The tree's record of its fitness, ``((key, value), ...)`` beginning with its name; () for the entropy fitness
    of ``phase1.entropy`` (its variants are its choices) and any other fitness the tree does not record.

    Raises:
        ValueError: a fitness that is not found, a value refused, or an entropy variant other than phase1.entropy's
            (naming the field).
    """
    given = dict(given)
    if not given:
        return ()  # the entropy of phase1.entropy: found when phase 1 runs
    name = given.pop("name", entropy)
    if name in ENTROPIES and name != entropy:
        raise ValueError(f"config field '{PREFIX}.name': the entropy variant {name} is phase1.entropy's choice: "
                         f"set phase1.entropy = {name}")
    if name in ENTROPIES and given:
        raise ValueError(f"config field '{PREFIX}.{next(iter(given))}': the entropy fitness takes its fields from "
                         f"phase1 and clusters")
    try:
        fields = resolve(name).record(given)
    except ValueError as e:
        raise ValueError(f"config field '{PREFIX}.name': {e}" if "config field" not in str(e) else str(e)) from None
    return (("name", name), *fields.items()) if fields else ()


def as_dotted(rec: tuple) -> dict:
    """The record's fields by dotted name."""
    return {f"{PREFIX}.{k}": v for k, v in rec}


def from_toml(table, source: str) -> dict:
    """The dotted fields of config.toml's ``[fitness]`` table.

    Raises:
        ValueError: naming the source, when it is not a table of values.
    """
    if not isinstance(table, dict) or any(isinstance(v, dict) for v in table.values()):
        raise ValueError(f"{source}: '{PREFIX}' must be a table [{PREFIX}] of its name and parameters")
    return {f"{PREFIX}.{k}": v for k, v in table.items()}
