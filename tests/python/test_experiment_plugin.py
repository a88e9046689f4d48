"""A plug-in method through the whole experiment: examples/count_based given as count_based:CountBased beside the
built-ins, on every executor, with its Table 1 row, its tests against every method, its figures' lines, its mechanism
row, its replay page, resume and the report command; the same bytes wherever it ran."""

import csv
import json
import os
import subprocess
import sys

import pytest

from evite.cli import main

pytestmark = pytest.mark.slow

from conftest import ROOT  # noqa: E402

EXAMPLE = ROOT / "examples" / "count_based"
METHOD = "count_based:CountBased"
ARGS = ["reproduce", "--methods", f"im,evite,{METHOD},braitenberg", "--arenas", "easy", "--runs", "2", "--epochs", "3",
        "--steps", "150", "--generations", "2", "--offspring", "4", "--parents", "2", "--archive-epochs", "1",
        "--restarts", "1", "--lam", "40", "--mu", "10", "--seed", "4", "--method-param", f"{METHOD}.hold=2",
        "--no-progress"]


def _outputs(folder):
    """Every file of a reproduction but its wall times and locks, the folder's own path replaced."""
    return {p.relative_to(folder).as_posix(): p.read_bytes().replace(str(folder).encode(), b"OUT")
            for p in sorted(folder.rglob("*")) if p.is_file() and p.name not in ("timing.json", ".evite.lock")}


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    out = tmp_path_factory.mktemp("plugin") / "local"
    sys.path.insert(0, str(EXAMPLE))
    try:
        assert main([*ARGS, "--out", str(out), "--executor", "local"]) == 0
    finally:
        sys.path.remove(str(EXAMPLE))
    return out


def _cli(args, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(EXAMPLE)}
    return subprocess.run([sys.executable, "-m", "evite", *args],
                          capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600)


def test_its_row_tests_figures_and_mechanism_are_in_the_report(local):
    rows = {r["method"]: r for r in csv.DictReader(open(local / "table1.csv"))}
    assert list(rows) == ["im", "evite", "braitenberg", METHOD]  # the built-ins in their order, then the plug-in
    assert rows[METHOD]["runs"] == "2" and rows[METHOD]["n_s"] == rows["im"]["n_s"]
    assert float(rows[METHOD]["babbling_frac"]) == 0.0  # no modes
    table = (local / "table1.md").read_text()
    assert "count-based 1 visit | count-based 2 visits" in table and "| easy | count-based |" in table
    stats = (local / "stats.md").read_text()
    for other in ("IM", "EvITE", "Braitenberg"):  # tested against every method
        assert f"| easy | p1 | count-based | {other} |" in stats or f"| easy | p1 | {other} | count-based |" in stats
    mechanism = stats[stats.index("## What the robot does"):]
    row = next(line for line in mechanism.splitlines() if line.startswith("| easy | count-based |"))
    assert "—" not in row.split("|")[3]  # its top state, named by the state it exposes
    assert (local / "fig2.png").stat().st_size > 0 and (local / "fig3.png").stat().st_size > 0
    page = (local / "replay-easy.html").read_text()
    assert '"label":"count-based"' in page
    config = (local / "config.toml").read_text()
    assert f'[method."{METHOD}"]\n' in config and "hold = 2\n" in config


def test_a_process_pool_and_dask_write_the_bytes_of_one_process(local, tmp_path):
    want = _outputs(local)
    for executor in ("process", "dask"):
        out = tmp_path / executor
        r = _cli([*ARGS, "--out", str(out), "--executor", executor, "--workers", "2"], tmp_path)
        assert r.returncode == 0, r.stderr
        got = _outputs(out)
        assert sorted(got) == sorted(want) and [k for k in want if got[k] != want[k]] == []


def test_its_config_reruns_it_and_a_resume_makes_nothing_again(local, tmp_path):
    r = _cli(["reproduce", "--config", str(local / "config.toml"), "--out", str(local), "--resume", "--no-progress",
              "--executor", "local"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads((local / "timing.json").read_text())["phase2_runs"] == 0
    again = tmp_path / "again"
    r = _cli(["reproduce", "--config", str(local / "config.toml"), "--out", str(again), "--no-progress",
              "--executor", "local"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert (again / "table1.csv").read_bytes() == (local / "table1.csv").read_bytes()
    # another value of its parameter is another config
    r = _cli([*ARGS, "--method-param", f"{METHOD}.hold=3", "--out", str(local), "--resume", "--executor", "local"],
             tmp_path)
    assert r.returncode == 2 and f"fields method.{METHOD}.hold" in r.stderr


def test_report_and_replay_take_it_as_any_method(local, tmp_path):
    r = _cli(["report", str(local), "--measure", "footprint"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "count-based" in (local / "measure-footprint" / "table1.md").read_text()
    r = _cli(["replay", str(local), "--method", METHOD, "--epoch", "1", "--out", str(tmp_path / "p.html"),
              "--no-progress"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert "count-based: epoch 1:" in r.stdout and "recorded" in r.stdout
