"""What the configuration tree knows of each field besides its default, and the checks made from it.

A section of the tree is a frozen dataclass whose fields are made by :func:`param` (a default, one line of meaning,
a unit, a range) or by :func:`cpp_param` (a field whose default the C++ core declares); every value is checked
when a section is made.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing

from evite import _core

_CPP = _core.defaults()


@dataclasses.dataclass(frozen=True)
class Spec:
    """What the tree knows of one field besides its default.

    Attributes:
        doc: one line: what the field means.
        unit: its unit, or "" when it has none.
        lo, hi: the closed range of a number (None: unbounded on that side).
        above: the number must be strictly greater than ``lo``.
        choices: the accepted strings (for a str, or each item of a list).
        source: where the default comes from: ``"cpp:SECTION.NAME"`` or ``""``.
    """

    doc: str
    unit: str = ""
    lo: float | None = None
    hi: float | None = None
    above: bool = False
    choices: tuple[str, ...] | None = None
    source: str = ""

    def range_text(self) -> str:
        if self.choices is not None:
            return "one of " + ", ".join(self.choices)
        if self.lo is None and self.hi is None:
            return ""
        lo = "" if self.lo is None else (f"> {_num(self.lo)}" if self.above else f">= {_num(self.lo)}")
        hi = "" if self.hi is None else f"<= {_num(self.hi)}"
        return " and ".join(x for x in (lo, hi) if x)


def _num(x) -> str:
    if isinstance(x, int):
        return str(x)
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def param(default, doc: str, *, unit: str = "", lo=None, hi=None, above: bool = False, choices=None, source: str = ""):
    """A field of a section: its default and its Spec."""
    spec = Spec(doc=doc, unit=unit, lo=lo, hi=hi, above=above, choices=tuple(choices) if choices else None,
                source=source)
    return dataclasses.field(default=default, metadata={"spec": spec})


def cpp_param(key: str, doc: str, *, unit: str = "", lo=None, hi=None, above: bool = False, choices=None):
    """A field whose default is the C++ core's (``_core.defaults()[SECTION][NAME]``, key ``SECTION.NAME``)."""
    section, name = key.split(".")
    try:
        default = _CPP[section][name]
    except KeyError:
        raise RuntimeError(f"the C++ core has no default '{key}'") from None
    return param(default, doc, unit=unit, lo=lo, hi=hi, above=above, choices=choices, source=f"cpp:{key}")


class Section:
    """A frozen dataclass of fields made by :func:`param`; checked when made."""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if isinstance(getattr(self, f.name), Section):
                continue
            _check_value(self, f)
        self.check()

    def check(self) -> None:
        """Rules between fields of the section (ValueError naming the field)."""

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)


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
        if spec.choices is not None and value not in spec.choices:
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

