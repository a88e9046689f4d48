"""The plug-in methods' fields of the tree: ``method.NAME.KEY``, one ``[method.NAME]`` table of config.toml per
method of ``experiment.methods`` that has parameters or comes from another package than evite (its package and
version beside its parameters; evite.methods.registry). The experiment's own methods have none: a tree of them alone
is written, hashed and compared as it was before methods were plug-ins."""

from __future__ import annotations

#: the first part of a plug-in method's dotted field names, and its config.toml table
PREFIX = "method"


def is_method_field(name) -> bool:
    return isinstance(name, str) and name.startswith(PREFIX + ".")


def split(name: str) -> tuple[str, str]:
    """(method, key) of ``method.NAME.KEY`` (a name may hold dots: ``method.pkg.mod:Factory.KEY``)."""
    method, _, key = name[len(PREFIX) + 1:].rpartition(".")
    if not method or not key:
        raise ValueError(f"unknown config field '{name}': a method's field is {PREFIX}.NAME.KEY")
    return method, key


def records(methods: tuple, given: dict) -> tuple:
    """The tree's record of its methods' fields: ``((name, ((key, value), ...)), ...)`` for each method of
    ``methods`` that records any, in their order, from the values ``given`` ({name: {key: value}}; those of a method
    not listed are dropped) and the defaults.

    Raises:
        ValueError: a method that is not found, or a value refused (naming the field).
    """
    from evite.methods.registry import resolve  # cycle: evite.methods reads the tree

    out = []
    for name in methods:
        try:
            m = resolve(name)
        except ValueError as e:
            raise ValueError(f"config field 'experiment.methods': {e}") from None
        rec = m.record(given.get(name, {}))
        if rec:
            out.append((name, tuple(rec.items())))
    return tuple(out)


def merged(current: tuple, values: dict, methods: tuple) -> dict:
    """{name: {key: value}} of the record ``current`` with the dotted ``values`` set over it.

    Raises:
        ValueError: a value given for a method that is not one of ``methods``.
    """
    out = {name: dict(items) for name, items in current}
    for dotted, value in values.items():
        name, key = split(dotted)
        if name not in methods:
            raise ValueError(f"config field '{dotted}': {name} is not one of experiment.methods "
                             f"({', '.join(methods)})")
        out.setdefault(name, {})[key] = value
    return out


def as_dotted(record: tuple) -> dict:
    """The record's fields by dotted name."""
    return {f"{PREFIX}.{name}.{k}": v for name, items in record for k, v in items}


def toml_key(name: str) -> str:
    """A method's name as a TOML key: bare where TOML allows, quoted otherwise."""
    if name and all(c.isalnum() or c in "_-" for c in name) and name.isascii():
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def from_toml(table, source: str) -> dict:
    """The dotted fields of config.toml's ``[method]`` table: one table per method.

    Raises:
        ValueError: naming the source, when it is not a table of tables.
    """
    if not isinstance(table, dict) or not all(isinstance(v, dict) for v in table.values()):
        raise ValueError(f"{source}: '{PREFIX}' must hold one table per method, [{PREFIX}.NAME]")
    return {f"{PREFIX}.{name}.{k}": v for name, fields in table.items() for k, v in fields.items()}
