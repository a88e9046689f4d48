"""Phase 2's methods as plug-ins (docs/plugins.md).

A method is a factory registered in the ``evite.methods`` entry-point group, or named ``package.module:Factory``:
given the run's :class:`MethodContext`, it returns the controller the run starts with. The experiment's six methods
are registered so (:mod:`evite.methods.builtin`); :func:`resolve` finds any by name and :func:`start` makes a run's
controller, naming the method in every error.
"""

from evite.methods.context import MethodContext
from evite.methods.registry import GROUP, Method, Traits, method, names, registered, resolve
from evite.methods.start import start

__all__ = ["GROUP", "Method", "MethodContext", "Traits", "method", "names", "registered", "resolve", "start"]
