"""The command line's executor flags (``--workers``, ``--executor``, ``--scheduler``), the same in every command
that runs work, and the executor (evite.executors) they name."""

from __future__ import annotations

from evite.executors import Executor, check_choice, make_executor


def add_executor_flags(parser, *, work: str = "runs") -> None:
    """The flags every command that runs work takes, to say where: ``--workers``, ``--executor``, ``--scheduler``."""
    parser.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    parser.add_argument("--executor", choices=("process", "dask", "local"), default="process",
                        help=f"where {work} execute (default: %(default)s)")
    parser.add_argument("--scheduler", default=None,
                        help="Dask scheduler address, e.g. tcp://HOST:8786 (with --executor dask)")


def check_executor_args(args) -> None:
    """Refuses, before any work, what :func:`executor_of_args` would refuse of the parsed executor flags."""
    check_choice(args.executor, workers=args.workers, scheduler=args.scheduler)


def executor_of_args(args) -> Executor:
    """The executor the parsed flags of :func:`add_executor_flags` name."""
    return make_executor(args.executor, workers=args.workers, scheduler=args.scheduler)
