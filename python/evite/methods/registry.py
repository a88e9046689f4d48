"""Phase 2's methods found by name: an entry point of the ``evite.methods`` group, or ``package.module:Factory``
(evite.plugins).

A method is a factory: called with the run's :class:`~evite.methods.context.MethodContext` and its parameters as
keyword arguments, it returns the controller the run starts with, a C++ controller of ``evite._core`` or a Python
subclass of ``evite._core.RobotController`` (docs/plugins.md). Its parameters are fields of the tree
(``method.NAME.KEY``). The six methods of the experiment register here as any other does (pyproject.toml), from
:mod:`evite.methods.builtin`.
"""

from __future__ import annotations

import dataclasses
import functools

from evite import plugins

#: the entry-point group that names phase 2's methods
GROUP = "evite.methods"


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
class Method(plugins.Plugin):
    """A method found by name (evite.plugins.Plugin), and its :class:`Traits`."""

    traits: Traits = Traits()

    @property
    def label(self) -> str:
        return self.traits.label or self.name


def registered() -> dict:
    """Every entry point of the ``evite.methods`` group, by name (read once)."""
    return plugins.registered(GROUP)


def names() -> list[str]:
    """The registered methods' names, sorted."""
    return sorted(registered())


@functools.cache
def resolve(name: str) -> Method:
    """The method a name stands for: a registered name, or ``package.module:Factory``.

    Raises:
        ValueError: one line naming the method (evite.plugins.find).
    """
    found = plugins.find(GROUP, name, kind="method", field=f"method.{name}", argument="the run's context",
                         doc="docs/plugins.md")
    traits = getattr(found.factory, "method_traits", None)
    fields = {f.name: getattr(found, f.name) for f in dataclasses.fields(found)}
    return Method(**fields, traits=traits if isinstance(traits, Traits) else Traits())
