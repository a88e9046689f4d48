"""Plug-ins found by name: an entry point of a group (``evite.methods``, ``evite.fitness``), or
``package.module:Factory``.

A plug-in is a factory: one positional argument (what the run gives it), then its parameters as keyword-only
arguments, each with a default (a bool, an int, a float or a string). Its parameters are fields of the tree,
written to config.toml with the package the plug-in came from and its version, so that ``--config`` reruns the
run and a resume under another version of the package is refused. A group is read once per process.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import importlib.metadata
import inspect
import math
import re

#: the distribution of the package itself: its plug-ins record no version unless they have parameters
SELF = "evite"
#: what a plug-in's name may hold: a method's names a folder of every reproduction (runs/ARENA/NAME/)
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.:-]*")
#: the kinds a parameter may have, as its default's type
_KINDS = (bool, int, float, str)
#: what the tree records of a plug-in besides its parameters
RECORDED = ("package", "version")


@dataclasses.dataclass(frozen=True)
class Plugin:
    """A plug-in found by name.

    Attributes:
        name: the name the tree gives it.
        factory: what makes it: ``factory(argument, **params)``.
        target: where the factory was found, ``package.module:attribute``.
        params: each parameter's default, by name.
        package, version: the distribution it came from and its version ("" for a module of none).
        field: the dotted name of its table in the tree (``method.NAME``, ``fitness``), for messages.
    """

    name: str
    factory: object
    target: str
    params: dict
    package: str
    version: str
    field: str

    @property
    def recorded(self) -> bool:
        """Whether the tree records it in a table: it has parameters or comes from another package."""
        return bool(self.params) or self.package != SELF

    def record(self, given: dict) -> dict:
        """Its fields of the tree for the values ``given`` (text from the command line is read as the parameter's
        kind): its package, version and every parameter, defaults for those not given; {} for a plug-in the tree
        does not record.

        Raises:
            ValueError: an unknown parameter, a value of another kind, or a recorded package or version that is not
                the one installed (naming the field).
        """
        where = f"config field '{self.field}"
        for k, v in given.items():
            if k in RECORDED:
                have = self.package if k == "package" else self.version
                if v != have:
                    raise ValueError(f"{where}.{k}': the run was made with {self.package or 'the module'} "
                                     f"{k} {v!r}, but {have!r} is installed here: install that one to rerun it")
            elif k not in self.params:
                known = ", ".join(self.params) or "none"
                raise ValueError(f"{where}.{k}': {self.name} has no parameter '{k}' (its parameters: {known})")
        if not self.recorded:
            return {}
        values = {k: _typed(f"{where}.{k}'", given.get(k, d), d) for k, d in self.params.items()}
        return {"package": self.package, "version": self.version, **values}


def _typed(where: str, value, default):
    """``value`` as the kind of ``default``; text is read as that kind (a flag gives text)."""
    kind = type(default)
    if isinstance(value, str) and kind is not str:
        text = value.strip()
        try:
            if kind is bool:
                value = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}[text.lower()]
            else:
                value = kind(text)
        except (KeyError, ValueError):
            raise ValueError(f"{where} must be {_kind_name(kind)}, got {text!r}") from None
    ok = (isinstance(value, bool) if kind is bool else
          isinstance(value, int) and not isinstance(value, bool) if kind is int else
          isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) if kind is float else
          isinstance(value, str))
    if not ok:
        raise ValueError(f"{where} must be {_kind_name(kind)}, got {value!r}")
    return float(value) if kind is float else value


def _kind_name(kind) -> str:
    return {bool: "true or false", int: "an integer", float: "a finite number", str: "a string"}[kind]


@functools.cache
def registered(group: str) -> dict:
    """Every entry point of a group, by name (read once).

    Raises:
        ValueError: two distributions register one name.
    """
    found: dict = {}
    for ep in importlib.metadata.entry_points(group=group):
        other = found.get(ep.name)
        if other is not None and other.value != ep.value:
            raise ValueError(f"'{ep.name}' is registered twice in {group}, as {other.value} ({_dist(other)}) and as "
                             f"{ep.value} ({_dist(ep)}): uninstall one")
        found.setdefault(ep.name, ep)
    return found


def _dist(ep) -> str:
    return ep.dist.name if ep.dist is not None else "no package"


def find(group: str, name: str, *, kind: str, field: str, argument: str, doc: str) -> Plugin:
    """The plug-in a name stands for in a group: a registered name, or ``package.module:Factory``.

    Args:
        kind: what the group's plug-ins are called in messages ("method").
        field: its table's dotted name in the tree.
        argument: what the factory's one positional argument is ("the run's context").
        doc: the page that says how to write one.

    Raises:
        ValueError: one line naming the plug-in: no such plug-in, a module that cannot be imported, a factory that
            cannot be loaded, or parameters that are not keyword-only with a default of a known kind.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"{kind} {name!r}: a {kind}'s name is letters, digits and _ . : - (it names a folder)")
    if ":" in name:
        factory, package, version = _from_module(name, kind)
        target = name
    else:
        ep = registered(group).get(name)
        if ep is None:
            kinds = kind + ("es" if kind.endswith("s") else "s")
            raise ValueError(f"unknown {kind} '{name}': registered {kinds} are {', '.join(sorted(registered(group)))}; "
                             f"one of your own is given as package.module:Factory ({doc})")
        try:
            factory = ep.load()
        except Exception as e:  # noqa: BLE001  (whatever its import raises, the plug-in is named)
            raise ValueError(f"{kind} '{name}' ({ep.value}) cannot be loaded: {type(e).__name__}: {e}") from None
        target = ep.value
        package, version = (ep.dist.name, ep.dist.version) if ep.dist is not None else ("", "")
    return Plugin(name=name, factory=factory, target=target, params=_parameters(name, factory, kind, argument),
                  package=package, version=version, field=field)


def _from_module(name: str, kind: str):
    """``package.module:Factory``'s factory, and the distribution and version that installed its package."""
    module_name, _, attr = name.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:  # noqa: BLE001
        raise ValueError(f"{kind} '{name}': cannot import {module_name}: {type(e).__name__}: {e}") from None
    factory = module
    for part in attr.split("."):
        factory = getattr(factory, part, None)
        if factory is None:
            raise ValueError(f"{kind} '{name}': {module_name} has no {attr}")
    if not callable(factory):
        raise ValueError(f"{kind} '{name}': {attr} is not a factory (a callable)")
    dists = importlib.metadata.packages_distributions().get(module_name.split(".")[0], [])
    if not dists:
        return factory, "", ""
    return factory, dists[0], importlib.metadata.version(dists[0])


def _parameters(name: str, factory, kind: str, argument: str) -> dict:
    """A factory's parameters: its keyword-only arguments and their defaults, after the one positional argument."""
    try:
        signature = inspect.signature(factory)
    except (TypeError, ValueError):
        raise ValueError(f"{kind} '{name}': its factory's signature cannot be read") from None
    positional = [p for p in signature.parameters.values()
                  if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if len(positional) != 1:
        raise ValueError(f"{kind} '{name}': its factory must take one positional argument, {argument}, "
                         f"then keyword-only parameters (it takes {len(positional)} positional)")
    params = {}
    for p in signature.parameters.values():
        if p in positional:
            continue
        if p.kind is not p.KEYWORD_ONLY or p.default is p.empty or type(p.default) not in _KINDS:
            raise ValueError(f"{kind} '{name}': its factory's parameter '{p.name}' must be keyword-only with a "
                             f"default that is a bool, an int, a float or a string")
        params[p.name] = p.default
    if set(RECORDED) & set(params):
        raise ValueError(f"{kind} '{name}': 'package' and 'version' are what the tree records of it, not parameters")
    return params
