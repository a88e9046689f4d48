"""Named points of a run where a test can freeze it, to kill it there and nowhere else (docs/testing.md).

A test sets ``EVITE_TEST_STOP_AT`` to a point's name, or a shell pattern of names
(``phase1:easy:7:checkpoint:during``, ``write:*/runs/easy/im/run00.npz:before``). The first process of the run
that reaches a matching point writes one line to its stderr, ``evite: test stop at NAME (pid N)``, and stops its
whole process group (SIGSTOP): the caller, its workers and their helpers freeze at once, the one that matched at
exactly that point. The test then kills whom it wants and lets the rest go on (SIGCONT).

Without the variable, :func:`reach` returns at once and does nothing else: no result changes by a byte.

The points, each reached where its name says:

- ``write:PATH:before``, ``write:PATH:during``, ``write:PATH:after``: every file written through
  :func:`evite.outputs.atomic_path`, before its temporary is made, once the temporary holds the new bytes (not
  yet renamed), and once the rename is done. ``PATH`` is the file's path as the writer named it; a file
  rewritten often is named by a label of its writer instead (``phase1:ARENA:G:checkpoint``, generation ``G``).
- ``phase1:ARENA:G:rolled``: phase 1 in arena ``ARENA`` (the arena file's stem) has rolled out generation ``G``,
  before it scores, logs or checkpoints it.
- ``phase1:ARENA:archive:rolled``: the archive's re-runs of the best genomes are done, before any is written.
- ``kmeans:ARENA:SPACE:R``: ``R`` k-means restarts of a space (``sensors``, ``motors``) are done.
- ``replay:ARENA:METHOD``: a replay page's panel of a method in an arena is about to be replayed, in its worker.
"""

from __future__ import annotations

import fnmatch
import os
import signal

#: the environment variable that names the point to stop at
ENV = "EVITE_TEST_STOP_AT"


def reach(point: str) -> None:
    """This process is at ``point``: stop the process group there if ``EVITE_TEST_STOP_AT`` matches it."""
    wanted = os.environ.get(ENV)
    if not wanted or not fnmatch.fnmatchcase(point, wanted):
        return
    # one line of its own (a progress bar may be half drawn), written before any process of the group stops
    os.write(2, f"\nevite: test stop at {point} (pid {os.getpid()})\n".encode())
    os.killpg(os.getpgid(0), signal.SIGSTOP)
