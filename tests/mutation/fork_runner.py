"""Runs pytest on one mutant at a time, each in a fork of a process that imported the libraries once.

Started by python_mutants.py with the project's Python (``.venv``) and the
pytest arguments; then reads one JSON request a line on stdin, ``{"path": P,
"source": S, "timeout": T}``: writes S to P, runs pytest in a forked child
(which imports the package anew, so that it reads the mutant), puts P back as
it was, and answers one JSON line, ``{"status": int, "timeout": bool,
"seconds": float}``: pytest's exit status (0 passed, 1 a test failed, 2 to 5
the tests did not run: a collection error, an internal or usage error, no
test), or minus the signal that ended the child (a crash in the compiled core). A fork costs the tests' own time, not the seconds
NumPy, SciPy, scikit-learn, Matplotlib, pytest and the compiled core take to
import.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time


def run_child(pytest_args: list[str]) -> int:
    """In the child: forget every module of the package but its compiled core, and run pytest."""
    import pytest

    for name in list(sys.modules):
        if (name == "evite" or name.startswith("evite.")) and name != "evite._core":
            del sys.modules[name]
    import evite

    evite._core = sys.modules["evite._core"]  # as a first import leaves it
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    try:
        return int(pytest.main(pytest_args))
    except BaseException:  # noqa: BLE001 - pytest itself failed: its internal error's status
        return 3


def one(pytest_args: list[str], path: str, source: str, timeout: float) -> dict:
    with open(path, encoding="utf-8") as f:
        original = f.read()
    t0 = time.monotonic()
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(source)
        pid = os.fork()
        if pid == 0:
            os._exit(run_child(pytest_args))
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return {"status": os.waitstatus_to_exitcode(status), "timeout": False,
                        "seconds": time.monotonic() - t0}
            if time.monotonic() - t0 > timeout:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return {"status": None, "timeout": True, "seconds": time.monotonic() - t0}
            time.sleep(0.02)
    finally:
        with open(path, "w", encoding="utf-8") as f:
            f.write(original)


def main() -> int:
    pytest_args = sys.argv[1:]
    # what every test imports, once (one BLAS thread: a fork of a process with running BLAS threads can hang)
    os.environ["OPENBLAS_NUM_THREADS"] = os.environ["OMP_NUM_THREADS"] = "1"
    import matplotlib.figure  # noqa: F401
    import numpy  # noqa: F401
    import pytest  # noqa: F401
    import scipy.stats  # noqa: F401
    import sklearn.cluster  # noqa: F401

    import evite._core  # noqa: F401

    for line in sys.stdin:
        req = json.loads(line)
        print(json.dumps(one(pytest_args, req["path"], req["source"], float(req["timeout"]))), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
