"""examples/count_based, a method from outside the tree: installed with pip into a fresh virtual environment beside
the package's wheel, found by its entry point, run by `evite reproduce --methods count_based,im --preset quick`
(small settings), and found in table1.csv, its run files, its pages and config.toml."""

import csv
import json
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

pytestmark = pytest.mark.slow

SMALL = ["--arenas", "easy", "--runs", "2", "--epochs", "3", "--steps", "200", "--generations", "2", "--offspring", "4",
         "--parents", "2", "--archive-epochs", "1", "--restarts", "1", "--lam", "40", "--mu", "10", "--no-progress"]


def _run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, timeout=900, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, args))}: {r.stderr[-3000:]}"
    return r


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    """A fresh virtual environment with the package's wheel (built from this tree) and examples/count_based."""
    root = tmp_path_factory.mktemp("fresh")
    wheels = root / "wheels"
    # the wheel of this tree, from the build folder pip install . left (no rebuild when nothing changed)
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", str(ROOT), "-w", str(wheels)])
    (wheel,) = wheels.glob("evite-*.whl")
    venv = root / "venv"
    _run([sys.executable, "-m", "venv", str(venv)])
    # a copy of the example: pip builds it where it stands, and the tree stays as it is
    example = shutil.copytree(ROOT / "examples" / "count_based", root / "count_based")
    _run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q", str(wheel), str(example)])
    return venv


def test_pip_installs_it_and_its_entry_point_registers_the_method(fresh):
    r = _run([str(fresh / "bin" / "evite"), "methods", "--json", "count_based"])
    (m,) = json.loads(r.stdout)
    assert m == {"name": "count_based", "label": "count-based", "target": "count_based:CountBased",
                 "package": "evite-count-based", "version": "0.1.0", "params": {"hold": 1}, "reference": False,
                 "phase1_on_target": False}


def test_reproduce_runs_it_beside_im_into_table_1_its_runs_and_its_pages(fresh, tmp_path):
    out = tmp_path / "quick"
    _run([str(fresh / "bin" / "evite"), "reproduce", "--methods", "count_based,im", "--preset", "quick", *SMALL,
          "--out", str(out)], cwd=tmp_path)
    rows = {r["method"]: r for r in csv.DictReader(open(out / "table1.csv"))}
    assert list(rows) == ["im", "count_based"] and rows["count_based"]["runs"] == "2"
    assert float(rows["count_based"]["p1_median"]) > 0
    assert sorted(p.name for p in (out / "runs" / "easy" / "count_based").iterdir()) == ["run00.npz", "run01.npz"]
    assert '"label":"count-based"' in (out / "replay-easy.html").read_text()
    assert "| easy | count-based |" in (out / "stats.md").read_text()
    config = (out / "config.toml").read_text()
    assert '[method.count_based]\n' in config and 'package = "evite-count-based"\n' in config
    assert 'version = "0.1.0"\n' in config and "hold = 1\n" in config
