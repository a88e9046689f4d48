"""Targets: the capacities a table must fit, the capped-k rule, and --target in explore and reproduce."""

import dataclasses
import json

import numpy as np
import pytest

from evite import _core, tables
from evite.cli import main
from evite.evolution.fitness import epsilon_count
from evite.phase2.discretise import discretisation_key, discretise
from evite.params import Config
from evite.target import EPUCK2, host, parse_target


def _many_clusters(seed=0, n=3000):
    # far more sensor and motor ε-clusters than the e-puck2 holds
    rng = np.random.default_rng(seed)
    s = rng.uniform(0, 4095, size=(n, 8)).astype(np.float32)
    m = rng.uniform(-1000, 1000, size=(n, 2)).astype(np.float32)
    return s, m


def test_epuck2_caps_k_at_its_capacities_and_fits_the_robot():
    assert EPUCK2.cluster_counts(700, 20) == (24, 12)
    assert EPUCK2.cluster_counts(10, 5) == (10, 5)  # fewer ε-clusters than capacity: k is their count
    n_s, n_a = EPUCK2.cluster_counts(10**6, 10**6)
    assert n_s * n_a <= 288 and (EPUCK2.max_lam, EPUCK2.max_mu) == (500, 60)


def test_host_keeps_the_epsilon_count_and_refuses_more_than_it_holds():
    h = host()
    assert h.name == "host" and h.max_sensor_clusters == _core.Controller.MAX_SENSOR_CLUSTERS
    assert h.cluster_counts(700, 20) == (700, 20)
    # as many ε-clusters as it holds, and no more, fit
    full = (_core.Controller.MAX_SENSOR_CLUSTERS, _core.Controller.MAX_ACTION_CLUSTERS)
    assert h.cluster_counts(*full) == full
    with pytest.raises(ValueError, match="2000 sensor ε-clusters exceed the host controller's capacity of 1280"):
        h.cluster_counts(2000, 20)


def test_parse_target_names_and_capacities():
    assert parse_target("epuck2") is EPUCK2
    t = parse_target("32x9x500x60")
    assert (t.max_sensor_clusters, t.max_action_clusters, t.max_lam, t.max_mu, t.cap) == (32, 9, 500, 60, True)
    for bad, msg in (("robot", "host, epuck2 or SxAxLxM"), ("32x9", "SxAxLxM"), ("0x9x500x60", "n_s capacity"),
                     ("32x9x501x60", r"lam capacity must be in \[1, 500\]")):
        with pytest.raises(ValueError, match=msg):
            parse_target(bad)
    # a capacity of 1 is the lowest accepted, each capacity at once
    one = parse_target("1x1x1x1")
    assert (one.max_sensor_clusters, one.max_action_clusters, one.max_lam, one.max_mu) == (1, 1, 1, 1)


def test_a_target_is_frozen():
    # EPUCK2 is one object every caller shares: a capacity changed through one would change it for all
    with pytest.raises(dataclasses.FrozenInstanceError):
        EPUCK2.max_lam = 1000
    assert EPUCK2.max_lam == 500 and hash(EPUCK2) == hash(parse_target("epuck2"))


def test_a_target_refuses_windows_and_tables_it_cannot_hold():
    EPUCK2.check_windows(500, 60)
    # windows shorter than the capacities fit too
    EPUCK2.check_windows(499, 59)
    EPUCK2.check_windows(1, 1)
    with pytest.raises(ValueError, match="lam = 501 > 500, the most target epuck2 holds"):
        EPUCK2.check_windows(501, 60)
    with pytest.raises(ValueError, match="mu = 61 > 60"):
        EPUCK2.check_windows(500, 61)
    with pytest.raises(ValueError, match="the table needs n_s = 25 > 24"):
        EPUCK2.check_table(25, 12, 500, 60)
    # a table the size of the target's capacities fits, and one smaller in every size
    EPUCK2.check_table(24, 12, 500, 60)
    EPUCK2.check_table(10, 5, 100, 20)


def test_discretise_for_the_robot_runs_k_means_with_the_capped_k():
    s, m = _many_clusters()
    assert epsilon_count(s, 450.0) > 24 and epsilon_count(m, 150.0) > 12
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=1, seed=2, target=EPUCK2, sensor_space="raw")
    assert (d.n_s, d.n_a) == (24, 12)
    assert d.sensor_centres.shape == (24, 8) and d.motor_centres.shape == (12, 2)
    # without a target k stays the ε-cluster count
    h = discretise(s[:400], m[:400], eps_sensor=450.0, eps_motor=150.0, restarts=1, seed=2, sensor_space="raw")
    assert h.n_s == epsilon_count(s[:400], 450.0)


def test_the_tree_records_the_target_and_checks_its_windows(tmp_path):
    c = Config().with_values({"clusters.target": "host"})
    assert c.to_dict()["clusters.target"] == "host" and Config().clusters.target == "epuck2"
    with pytest.raises(ValueError, match="lam = 500 > 100, the most target 32x9x100x60 holds"):
        Config().with_values({"clusters.target": "32x9x100x60"})
    with pytest.raises(ValueError, match="target must be"):
        Config().with_values({"clusters.target": "phone"})
    # each target keeps its own discretisation beside phase 1
    archive = tmp_path / "archive.npz"
    archive.write_bytes(b"K")
    assert discretisation_key(archive, Config()) != discretisation_key(archive, c)


@pytest.fixture(scope="module")
def phase1(tmp_path_factory):
    out = tmp_path_factory.mktemp("p1") / "run"
    assert main(["evolve", "--arena", "easy", "--generations", "2", "--parents", "2", "--offspring", "4", "--steps", "300",
                 "--archive-epochs", "1", "--seed", "5", "--executor", "local", "--out", str(out), "--no-progress"]) == 0
    return out


def test_explore_for_the_epuck2_writes_tables_that_fit_it(phase1, tmp_path, capsys):
    out = tmp_path / "ex"
    capsys.readouterr()
    assert main(["explore", "--methods", "evite", "--target", "epuck2", "--phase1", str(phase1), "--epochs", "1",
                 "--steps", "200", "--restarts", "1", "--seed", "3", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[0])
    assert summary["target"] == "epuck2" and summary["n_s"] <= 24 and summary["n_a"] <= 12
    t = tables.read_tables(out / "tables.evtab")
    assert (t.sensor_centres.shape[0], t.motor_centres.shape[0]) == (summary["n_s"], summary["n_a"])
    assert json.loads((out / "summary.json").read_text())["target"] == "epuck2"


def test_explore_refuses_windows_the_target_cannot_hold(phase1, tmp_path, capsys):
    assert main(["explore", "--methods", "im", "--target", "24x12x500x40", "--mu", "50", "--phase1", str(phase1),
                 "--out", str(tmp_path / "o")]) == 2
    assert "mu = 50 > 40, the most target 24x12x500x40 holds" in capsys.readouterr().err
