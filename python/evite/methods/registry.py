"""Phase 2's methods found by name: an entry point of the ``evite.methods`` group, or ``package.module:Factory``.

A method is a factory: called with the run's :class:`~evite.methods.context.MethodContext` and its parameters as
keyword arguments, it returns the controller the run starts with, a C++ controller of ``evite._core`` or a Python
subclass of ``evite._core.RobotController`` (docs/plugins.md). Its parameters are the factory's keyword-only
arguments, each with a default (a bool, an int, a float or a string): they are fields of the tree
(``method.NAME.KEY``), written to config.toml with the package the method came from and its version, so that
``--config`` reruns the run and a resume under another version of the package is refused.

The six methods of the experiment register here as any other does (pyproject.toml), from
:mod:`evite.methods.builtin`. A registry is read once per process.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import importlib.metadata
import inspect
import math
import re

#: the entry-point group that names phase 2's methods
GROUP = "evite.methods"
#: the distribution of the package itself: its methods record no version (the tree's own fields decide them)
SELF = "evite"
#: what a method's name may hold: it names a folder of every reproduction (runs/ARENA/NAME/)
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.:-]*")
#: the kinds a parameter may have, as its default's type
_KINDS = (bool, int, float, str)


@dataclasses.dataclass(frozen=True)
class Traits:
    """What the experiment knows of a method besides its factory.

    Attributes:
        label: its name in tables and figures.
        reference: it learns nothing and reads nothing of phase 1, the discretisation or phase 2's parameters: its
            runs depend on the world, the arena and the seed alone, and readings that agree on those share them.
        phase1_on_target: its phase 1 runs on the target arena instead of phase 1's arena; in phase 1's arena it is
            not run (it would be its twin of the shared phase 1).
    """

    label: str | None = None
    reference: bool = False
    phase1_on_target: bool = False


def method(*, label: str | None = None, reference: bool = False, phase1_on_target: bool = False):
    """Marks a factory with its :class:`Traits` (a factory without them has the defaults, its label its name)."""

    def mark(factory):
        factory.method_traits = Traits(label=label, reference=reference, phase1_on_target=phase1_on_target)
        return factory

    return mark


@dataclasses.dataclass(frozen=True)
class Method:
    """A method found by name.

    Attributes:
        name: the name the tree gives it (``experiment.methods``).
        factory: what makes its controller: ``factory(context, **params)``.
        target: where the factory was found, ``package.module:attribute``.
        params: each parameter's default, by name.
        package, version: the distribution it came from and its version ("" for a module of none).
        traits: its :class:`Traits`.
    """

    name: str
    factory: object
    target: str
    params: dict
    package: str
    version: str
    traits: Traits

    @property
    def label(self) -> str:
        return self.traits.label or self.name

    @property
    def recorded(self) -> bool:
        """Whether the tree records it in a ``[method.NAME]`` table: it has parameters or comes from another package."""
        return bool(self.params) or self.package != SELF

    def record(self, given: dict) -> dict:
        """The ``[method.NAME]`` fields of the tree for the values ``given`` (text from the command line is read as
        the parameter's kind): its package, version and every parameter, defaults for those not given; {} for a
        method the tree does not record.

        Raises:
            ValueError: an unknown parameter, a value of another kind, or a recorded package or version that is not
                the one installed (naming the field).
        """
        where = f"config field 'method.{self.name}"
        for k, v in given.items():
            if k in ("package", "version"):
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
    """``value`` as the kind of ``default``; text is read as that kind (``--method-param`` gives text)."""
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
def registered() -> dict:
    """Every entry point of the ``evite.methods`` group, by name (read once).

    Raises:
        ValueError: two distributions register one name.
    """
    found: dict = {}
    for ep in importlib.metadata.entry_points(group=GROUP):
        other = found.get(ep.name)
        if other is not None and other.value != ep.value:
            raise ValueError(f"method '{ep.name}' is registered twice, as {other.value} ({_dist(other)}) and as "
                             f"{ep.value} ({_dist(ep)}): uninstall one")
        found.setdefault(ep.name, ep)
    return found


def _dist(ep) -> str:
    return ep.dist.name if ep.dist is not None else "no package"


def names() -> list[str]:
    """The registered methods' names, sorted."""
    return sorted(registered())


@functools.cache
def resolve(name: str) -> Method:
    """The method a name stands for: a registered name, or ``package.module:Factory``.

    Raises:
        ValueError: one line naming the method: no such method, a module that cannot be imported, a factory that
            cannot be loaded, or parameters that are not keyword-only with a default of a known kind.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"method {name!r}: a method's name is letters, digits and _ . : - (it names a folder)")
    if ":" in name:
        factory, package, version = _from_module(name)
        target = name
    else:
        ep = registered().get(name)
        if ep is None:
            raise ValueError(f"unknown method '{name}': registered methods are {', '.join(names())}; a method of "
                             f"your own is given as package.module:Factory (docs/plugins.md)")
        try:
            factory = ep.load()
        except Exception as e:  # noqa: BLE001  (whatever its import raises, the method is named)
            raise ValueError(f"method '{name}' ({ep.value}) cannot be loaded: {type(e).__name__}: {e}") from None
        target = ep.value
        package, version = (ep.dist.name, ep.dist.version) if ep.dist is not None else ("", "")
    traits = getattr(factory, "method_traits", None)
    if not isinstance(traits, Traits):
        traits = Traits()
    return Method(name=name, factory=factory, target=target, params=_parameters(name, factory), package=package,
                  version=version, traits=traits)


def _from_module(name: str):
    """``package.module:Factory``'s factory, and the distribution and version that installed its package."""
    module_name, _, attr = name.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:  # noqa: BLE001
        raise ValueError(f"method '{name}': cannot import {module_name}: {type(e).__name__}: {e}") from None
    factory = module
    for part in attr.split("."):
        factory = getattr(factory, part, None)
        if factory is None:
            raise ValueError(f"method '{name}': {module_name} has no {attr}")
    if not callable(factory):
        raise ValueError(f"method '{name}': {attr} is not a factory (a callable taking the run's context)")
    dists = importlib.metadata.packages_distributions().get(module_name.split(".")[0], [])
    if not dists:
        return factory, "", ""
    return factory, dists[0], importlib.metadata.version(dists[0])


def _parameters(name: str, factory) -> dict:
    """A factory's parameters: its keyword-only arguments and their defaults, after the one positional context."""
    try:
        signature = inspect.signature(factory)
    except (TypeError, ValueError):
        raise ValueError(f"method '{name}': its factory's signature cannot be read") from None
    positional = [p for p in signature.parameters.values()
                  if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if len(positional) != 1:
        raise ValueError(f"method '{name}': its factory must take one positional argument, the run's context, "
                         f"then keyword-only parameters (it takes {len(positional)} positional)")
    params = {}
    for p in signature.parameters.values():
        if p in positional:
            continue
        if p.kind is not p.KEYWORD_ONLY or p.default is p.empty or type(p.default) not in _KINDS:
            raise ValueError(f"method '{name}': its factory's parameter '{p.name}' must be keyword-only with a "
                             f"default that is a bool, an int, a float or a string")
        params[p.name] = p.default
    if {"package", "version"} & set(params):
        raise ValueError(f"method '{name}': 'package' and 'version' are what the tree records of it, not parameters")
    return params
