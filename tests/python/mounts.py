"""Real disks for the tests that need them: a tmpfs or a bind mount, unmounted after.

Where this machine does not let the tests mount, a test skips, or fails under EVITE_REQUIRE_MOUNT=1 (set by make
test), where a skip would leave the real disk untested.
"""

import contextlib
import os
import subprocess
from pathlib import Path

import pytest


def mount(*args: str) -> bool:
    """Whether ``mount ARGS`` succeeded."""
    return subprocess.run(["mount", *args], capture_output=True).returncode == 0


def no_mount(why: str) -> None:
    """Skips the test, or fails it under EVITE_REQUIRE_MOUNT=1."""
    if os.environ.get("EVITE_REQUIRE_MOUNT") == "1":
        pytest.fail(f"{why}; EVITE_REQUIRE_MOUNT=1 (set by make test) requires the real disk")
    pytest.skip(why)


@contextlib.contextmanager
def mounted(target: Path, *args: str):
    """``mount ARGS TARGET`` for the block, unmounted after."""
    target.mkdir(parents=True, exist_ok=True)
    if not mount(*args, str(target)):
        no_mount(f"this machine does not let the tests mount ({' '.join(args)}): the injected tests stand for it")
    try:
        yield target
    finally:
        subprocess.run(["umount", "-l", str(target)], capture_output=True)


@contextlib.contextmanager
def read_only(folder: Path):
    """``folder`` read-only for the block (a read-only bind mount of itself)."""
    with mounted(folder, "--bind", str(folder)):
        if not mount("-o", "remount,bind,ro", str(folder)):
            no_mount("this machine does not let the tests remount a bind mount read-only")
        yield folder
