"""Shared fixtures of the Python tests."""

import shutil
import sys
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def controller_binary() -> str:
    """The standalone evite-controller, installed beside the Python package (or on PATH)."""
    here = Path(sys.executable).parent / "evite-controller"
    found = str(here) if here.exists() else shutil.which("evite-controller")
    if found is None:
        pytest.fail("evite-controller is not installed beside the Python package")
    return found
