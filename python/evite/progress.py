"""Progress on stderr: each stage of a command that can last more than a few seconds shows one tqdm bar named
after what it does (``k-means sensors, k=24``, ``evolve``, ``runs``), and ``--no-progress`` hides every bar."""

from __future__ import annotations

import contextlib

from tqdm import tqdm


def add_flag(parser) -> None:
    """The ``--no-progress`` flag, the same in every command."""
    parser.add_argument("--no-progress", action="store_true", help="no progress bars on stderr")


def bar(desc: str, total: int | None = None, *, enabled: bool = True, unit: str = "it", initial: int = 0, **options):
    """A tqdm bar on stderr named ``desc`` (``options`` go to tqdm); one that shows nothing unless ``enabled``."""
    return tqdm(total=total, initial=initial, desc=desc, unit=unit, disable=not enabled, dynamic_ncols=True, **options)


@contextlib.contextmanager
def stage(desc: str, *, enabled: bool = True):
    """A stage of one piece of work: its name while it runs, and the time it took once done."""
    with bar(desc, total=1, enabled=enabled, bar_format="{desc} [{elapsed}]") as b:
        yield
        b.update(1)
