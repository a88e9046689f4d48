"""A run's controller made by its method, and the errors of a method's code named by the method: an unknown name,
a factory that raises or returns no controller, a Python controller that raises or sets wheels the robot cannot
take, each one line that names the method."""

from __future__ import annotations

import contextlib
import traceback

from evite import _core
from evite.methods.registry import resolve


def _where(e: BaseException) -> str:
    """`` (file:line)`` of the innermost frame that raised ``e``, or ""."""
    frames = traceback.extract_tb(e.__traceback__)
    return f" ({frames[-1].filename}:{frames[-1].lineno})" if frames else ""


def start(context):
    """The controller the method of ``context`` starts its run with: ``factory(context, **parameters)``.

    Raises:
        ValueError: naming the method: it is unknown, its factory raised (the error's kind, text and place), or
            what it returned is not a controller.
    """
    m = resolve(context.method)
    try:
        controller = m.factory(context, **context.params)
    except Exception as e:  # noqa: BLE001  (whatever a factory raises, the method is named)
        raise ValueError(f"method '{m.name}': its factory {m.target} raised {type(e).__name__}: {e}{_where(e)}") from e
    if not isinstance(controller, (_core.RobotController, _core.Controller)):
        raise ValueError(f"method '{m.name}': its factory {m.target} returned a {type(controller).__name__}, not a "
                         f"controller (one of evite._core's, or a subclass of evite._core.RobotController)")
    return controller


def is_python(controller) -> bool:
    """Whether a controller is a Python subclass of ``evite._core.RobotController`` (not one of the C++ ones)."""
    return isinstance(controller, _core.RobotController) and type(controller).__module__ != _core.__name__


@contextlib.contextmanager
def naming(method: str, controller):
    """Runs the block that drives ``controller``: wheels it cannot take, or an error raised by a Python controller's
    own code, become one ValueError naming the method (an interrupt passes as it is)."""
    try:
        yield
    except _core.WheelsError as e:
        raise ValueError(f"method '{method}': its controller's {e}") from e
    except Exception as e:  # noqa: BLE001
        if not is_python(controller) or isinstance(e, KeyboardInterrupt):
            raise
        raise ValueError(f"method '{method}': its controller raised {type(e).__name__}: {e}{_where(e)}") from e
