"""Shared fixtures of the Python tests."""

import importlib.util
import shutil
import sys
from pathlib import Path

import pytest


#: the repository's root
ROOT = Path(__file__).resolve().parents[2]


def load_tool(name: str, module: str):
    """A tool of tools/ (tools/NAME.py), imported as a module named ``module``."""
    spec = importlib.util.spec_from_file_location(module, ROOT / "tools" / f"{name}.py")
    loaded = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(loaded)
    return loaded


@pytest.fixture(scope="session")
def controller_binary() -> str:
    """The standalone evite-controller, installed beside the Python package (or on PATH)."""
    here = Path(sys.executable).parent / "evite-controller"
    found = str(here) if here.exists() else shutil.which("evite-controller")
    if found is None:
        pytest.fail("evite-controller is not installed beside the Python package")
    return found


#: a small reproduction: one arena, the three methods of the paper, one run of 3 epochs, from one phase 1 of one
#: lineage shared by the runs (the layout the tests of a folder's files read; the default's lineages and phase 1
#: per run have tests of their own)
SMALL = {"experiment.phase1_runs": "shared", "phase1.lineages": 1, "experiment.arenas": ("easy",), "experiment.methods": ("curiosity", "im", "evite"), "experiment.runs": 1,
         "experiment.epochs": 3, "sim.steps": 200, "seed": 3, "phase1.generations": 2, "phase1.offspring": 4,
         "phase1.parents": 2, "phase1.archive_epochs": 1, "clusters.restarts": 1, "phase2.lam": 40, "phase2.mu": 10}


@pytest.fixture(scope="session")
def small_reproduction(tmp_path_factory) -> Path:
    """A finished small reproduction folder, with its replay page (replay-easy.html); tests copy it to change it."""
    from evite.executors import LocalExecutor
    from evite.experiment.reproduce import reproduce
    from evite.params import Config

    out = tmp_path_factory.mktemp("small") / "repro"
    reproduce(Config().with_values(SMALL), out, executor=LocalExecutor(), progress=False, replay_pages=True)
    return out
