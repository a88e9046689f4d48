"""What the configuration tree knows of each field besides its default, and the checks made from it.

A section of the tree is a frozen dataclass whose fields are made by :func:`param` (a default, one line of meaning,
a unit, a range) or by :func:`cpp_param` (a field of a C++ parameter struct: its default, unit, range, meaning and
checks are the C++ field table's, ``_core.FIELDS``). :func:`cpp_section` makes a section of a whole C++ struct, so
that a field added to the struct's table is a field of the tree, a key of config.toml and a flag with nothing
written here. Every value is checked when a section is made: its type here, a C++ field's range by the C++ check
(``_core.check_params``), which names the field it refuses.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing

from evite import _core

#: the C++ parameter structs' field descriptors, by struct and field name
CPP_FIELDS = {struct: {d["name"]: d for d in described} for struct, described in _core.FIELDS.items()}
#: the Python type of each kind of C++ field
_KINDS = {"int": int, "float": float, "option": str}
#: the sensor model's fields (evite/robot/sensor_model.hpp): one concept, the same field in each C++ struct that holds
#: it (the world's IR table is phase 1's scoring's and the controller's)
SENSOR_MODEL = tuple(_core.SENSOR_MODEL)


@dataclasses.dataclass(frozen=True)
class Spec:
    """What the tree knows of one field besides its default.

    Attributes:
        doc: one line: what the field means.
        unit: its unit, or "" when it has none.
        lo, hi: the closed range of a number (None: unbounded on that side).
        above: the number must be strictly greater than ``lo``.
        choices: the accepted strings (for a str, or each item of a list).
        source: the C++ field it is, ``"cpp:STRUCT.NAME"``, or ``""`` for a field of the tree alone.
        cpp_range: a C++ field's range, as its check says it (the C++ check applies it, not this module).
        open: an open modelling choice of the paper, one that a reading sets (docs/fidelity.md).
        absent: the value a run had when its config.toml, written by evite before the field existed, does not list
            it: the field's default when it was made (None: its default now, which has not changed since).
        added: a field added after runs were recorded without it: at the value those runs had (``absent``, else
            its default) it is left out of the tree's identity (:meth:`evite.params.Config.identity`), so that those
            runs' hashes and phase-1 keys stay the config's, whatever its default becomes.
    """

    doc: str
    unit: str = ""
    lo: float | None = None
    hi: float | None = None
    above: bool = False
    choices: tuple[str, ...] | None = None
    source: str = ""
    cpp_range: str = ""
    open: bool = False
    absent: object = None
    added: bool = False

    def range_text(self) -> str:
        if self.cpp_range:
            return self.cpp_range
        if self.choices is not None:
            return "one of " + ", ".join(self.choices)
        if self.lo is None and self.hi is None:
            return ""
        lo = "" if self.lo is None else (f"> {_num(self.lo)}" if self.above else f">= {_num(self.lo)}")
        hi = "" if self.hi is None else f"<= {_num(self.hi)}"
        return " and ".join(x for x in (lo, hi) if x)

    def cpp_field(self) -> tuple[str, str] | None:
        """(struct, name) of a C++ field, or None."""
        return tuple(self.source[len("cpp:"):].split(".")) if self.source else None


def _num(x) -> str:
    if isinstance(x, int):
        return str(x)
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def param(default, doc: str, *, unit: str = "", lo=None, hi=None, above: bool = False, choices=None,
          open: bool = False, absent=None, added: bool = False):
    """A field of a section: its default and its Spec (``open``: an open choice of the paper; ``absent``: the value
    of an older config.toml that does not list it, where the default has changed since the field was made;
    ``added``: left out of the tree's identity at its default)."""
    spec = Spec(doc=doc, unit=unit, lo=lo, hi=hi, above=above, choices=tuple(choices) if choices else None, open=open,
                absent=absent, added=added)
    return dataclasses.field(default=default, metadata={"spec": spec})


def _cpp_descriptor(key: str) -> dict:
    struct, name = key.split(".")
    try:
        return CPP_FIELDS[struct][name]
    except KeyError:
        raise RuntimeError(f"the C++ core has no field '{key}'") from None


def cpp_param(key: str, doc: str | None = None, *, open: bool = False, absent=None):
    """A field that is the C++ field ``STRUCT.NAME`` (``_core.FIELDS``): its default, unit, range and checks are the
    C++ table's; ``doc`` replaces its meaning where the tree's field means more (the epochs of an evaluation);
    ``open`` and ``absent`` as :func:`param`'s."""
    d = _cpp_descriptor(key)
    spec = Spec(doc=doc or d["doc"], unit=d["unit"], choices=d["choices"], source=f"cpp:{key}", cpp_range=d["range"],
                open=open, absent=absent)
    return dataclasses.field(default=d["default"], metadata={"spec": spec})


def cpp_fields(struct: str, *, exclude: tuple[str, ...] = (), open: tuple[str, ...] = (),
               absent: dict | None = None) -> list[tuple[str, type, dataclasses.Field]]:
    """Every field of a C++ struct but ``exclude``, in its table's order, as ``dataclasses.make_dataclass`` takes them;
    those named in ``open`` are open choices of the paper, and ``absent`` gives fields' values as :func:`param`'s."""
    absent = absent or {}
    unknown = (set(open) | set(absent)) - set(CPP_FIELDS[struct])
    if unknown:
        raise RuntimeError(f"the C++ struct '{struct}' has no field {', '.join(sorted(unknown))}")
    return [(name, _KINDS[d["kind"]], cpp_param(f"{struct}.{name}", open=name in open, absent=absent.get(name)))
            for name, d in CPP_FIELDS[struct].items() if name not in exclude]


def cpp_fields_held(struct: str, *sections) -> tuple[str, ...]:
    """The fields of a C++ struct that fields of the given sections already are, in the struct's order: a field of
    that struct, or a sensor-model field (:data:`SENSOR_MODEL`) of any struct that holds it."""
    held = set()
    for section in sections:
        for f in dataclasses.fields(section):
            where = f.metadata["spec"].cpp_field() if "spec" in f.metadata else None
            if where and (where[0] == struct or where[1] in SENSOR_MODEL):
                held.add(where[1])
    return tuple(name for name in CPP_FIELDS[struct] if name in held)


def cpp_section(name: str, doc: str, fields: list, *, module: str, check=None) -> type:
    """A section (a frozen dataclass) of the given fields, such as :func:`cpp_fields` makes, and the rules between
    them in ``check``."""
    namespace = {"__doc__": doc, "__module__": module}
    if check is not None:
        namespace["check"] = check
    return dataclasses.make_dataclass(name, fields, bases=(Section,), frozen=True, namespace=namespace)


class Section:
    """A frozen dataclass of fields made by :func:`param` or :func:`cpp_param`; checked when made."""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if isinstance(getattr(self, f.name), Section) or "spec" not in f.metadata:
                continue
            _check_value(self, f)
        _check_cpp_fields(self)
        self.check()

    def check(self) -> None:
        """Rules between fields of the section (ValueError naming the field)."""

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)


def _check_cpp_fields(section) -> None:
    """The C++ checks of the section's C++ fields, struct by struct (the other fields of a struct at their
    defaults): the first field refused, named as the tree names it."""
    by_struct: dict[str, dict] = {}
    names: dict[tuple[str, str], str] = {}
    for f in dataclasses.fields(section):
        where = f.metadata["spec"].cpp_field() if "spec" in f.metadata else None
        if where:
            by_struct.setdefault(where[0], {})[where[1]] = getattr(section, f.name)
            names[where] = f.name
    for struct, values in by_struct.items():
        refused = _core.check_params(struct, values)
        if refused is not None:
            field, problem = refused
            name = names[(struct, field)]
            raise ValueError(f"config field '{_section_name(type(section))}{name}' {problem}, got {values[field]!r}")


@functools.lru_cache(maxsize=None)
def _hints(section_cls) -> dict:
    return typing.get_type_hints(section_cls)


def _kind(section_cls, name: str):
    return _hints(section_cls)[name]


def _check_value(section, f: dataclasses.Field) -> None:
    spec: Spec = f.metadata["spec"]
    value = getattr(section, f.name)
    where = f"{_section_name(type(section))}{f.name}"
    kind = _kind(type(section), f.name)

    def bad(what: str):
        raise ValueError(f"config field '{where}' {what}, got {value!r}")

    if kind is bool:
        if not isinstance(value, bool):
            bad("must be true or false")
        return
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            bad("must be an integer")
    elif kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            bad("must be a finite number")
        object.__setattr__(section, f.name, float(value))
        value = float(value)
    elif kind is str:
        if not isinstance(value, str) or not value:
            bad("must be a non-empty string")
        if spec.choices is not None and not spec.source and value not in spec.choices:  # a C++ option: C++ checks it
            bad(f"must be one of {', '.join(spec.choices)}")
        return
    else:  # tuple[str, ...]
        if isinstance(value, list):
            value = tuple(value)
            object.__setattr__(section, f.name, value)
        if not isinstance(value, tuple) or not value or not all(isinstance(x, str) and x for x in value):
            bad("must be a non-empty list of strings")
        if spec.choices is not None:
            for x in value:
                if x not in spec.choices:
                    bad(f"has '{x}': each must be one of {', '.join(spec.choices)}")
        if len(set(value)) != len(value):
            bad("lists an item twice")
        return
    if spec.lo is not None and (value <= spec.lo if spec.above else value < spec.lo):
        bad(f"must be {spec.range_text()}")
    if spec.hi is not None and value > spec.hi:
        bad(f"must be {spec.range_text()}")


_SECTION_NAMES: dict[type, str] = {}


def _section_name(cls) -> str:
    name = _SECTION_NAMES.get(cls, "")
    return f"{name}." if name else ""

