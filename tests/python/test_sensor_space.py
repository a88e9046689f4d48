"""Sensor spaces through evite._core and the Python layers that use them:
the transform against its closed forms, the controller's lookup, phase-1
scoring and the k-means discretisation in each space."""

import math

import numpy as np
import pytest

from evite import _core
from evite.evolution.fitness import SensorimotorFitness
from evite.phase2.discretise import discretise, load_discretisation, save_discretisation

WEBOTS2022 = [(0, 4095), (0.005, 2133.33), (0.01, 1465.73), (0.015, 601.46), (0.02, 383.84), (0.03, 234.93),
              (0.04, 158.03), (0.05, 120), (0.06, 104.09), (0.07, 67.19)]


def _readings(seed=0, n=2000):
    rng = np.random.default_rng(seed)
    near = rng.uniform(0, 4095, (n, 8))
    far = rng.uniform(60, 700, (n, 8))
    return np.where(rng.random((n, 8)) < 0.3, near, far).astype(np.float32)


def test_distance_space_is_linear_in_the_table_distance():
    raw = np.array([[v for _, v in WEBOTS2022[:8]], [v for _, v in WEBOTS2022[2:]]], np.float32)
    want = np.array([[4095 * (1 - d / 0.07) for d, _ in WEBOTS2022[:8]], [4095 * (1 - d / 0.07) for d, _ in WEBOTS2022[2:]]])
    np.testing.assert_allclose(_core.sensor_transform(raw, space="distance"), want, atol=2e-3)


def test_log_space_is_the_closed_form_and_raw_is_the_identity():
    raw = _readings()
    np.testing.assert_allclose(_core.sensor_transform(raw, space="log"), 4095 * np.log1p(raw) / math.log(4096), atol=2e-3)
    assert _core.sensor_transform(raw, space="raw").tobytes() == raw.tobytes()


def test_unknown_space_and_table_are_refused_naming_the_values():
    raw = _readings(n=3)
    with pytest.raises(ValueError, match=r"space must be one of raw, distance, log, got 'linear'"):
        _core.sensor_transform(raw, space="linear")
    with pytest.raises(ValueError, match=r"ir_table must be one of webots2022, webots6, got 'webots7'"):
        _core.sensor_transform(raw, space="distance", ir_table="webots7")
    with pytest.raises(ValueError, match=r"raw: expected shape \(n, 8\)"):
        _core.sensor_transform(raw[:, :7], space="log")


@pytest.mark.parametrize("space", ["distance", "log"])
def test_controller_in_a_space_steps_as_a_raw_one_fed_transformed_readings(space):
    raw = _readings(1, 1500)
    centres = _core.sensor_transform(_readings(2, 40), space=space)
    mc = np.array([[-500, -500], [500, -500], [-500, 500], [500, 500]], np.float32)
    a = _core.Controller(centres, mc, mc - 200, mc + 200, lam=16, mu=12, seed=4, sensor_space=space)
    b = _core.Controller(centres, mc, mc - 200, mc + 200, lam=16, mu=12, seed=4)
    ra, rb = a.step_many(raw), b.step_many(_core.sensor_transform(raw, space=space))
    for x, y in zip(ra, rb):
        assert x.tobytes() == y.tobytes()
    assert len(set(ra[1].tolist())) > 10
    assert a.params["sensor_space"] == space and b.params["sensor_space"] == "raw"


def test_controller_refuses_an_unknown_option():
    mc = np.zeros((1, 2), np.float32)
    with pytest.raises(ValueError, match="sensor_space must be one of raw, distance, log, got 'lin'"):
        _core.Controller(np.zeros((1, 8), np.float32), mc, mc, mc, sensor_space="lin")


@pytest.mark.parametrize("space", ["raw", "distance", "log"])
def test_phase1_scoring_clusters_in_the_space(space):
    raw = _readings(3, 600).reshape(2, 1, 300, 8)
    motors = np.random.default_rng(4).uniform(-1000, 1000, (2, 1, 300, 2)).astype(np.float32)
    # run-long clusters, whose centres are kept; the oracle scores the transformed readings as raw values
    f = SensorimotorFitness(eps_sensor=450.0, eps_motor=300.0, sensor_space=space, clusters="run")
    oracle = SensorimotorFitness(eps_sensor=450.0, eps_motor=300.0, sensor_space="raw", clusters="run")
    transformed = _core.sensor_transform(raw.reshape(-1, 8), space=space).reshape(raw.shape)
    assert f.score(raw, motors).tobytes() == oracle.score(transformed, motors).tobytes()
    assert f.sensor_clusters.centres.tobytes() == oracle.sensor_clusters.centres.tobytes()
    again = SensorimotorFitness.from_state(f.state())
    assert again.options == f.options and again.n_s == f.n_s


def test_scoring_space_changes_the_clusters():
    raw = _readings(3, 600).reshape(1, 1, 600, 8)
    motors = np.zeros((1, 1, 600, 2), np.float32)
    sizes = {}
    for space in ("raw", "distance"):
        f = SensorimotorFitness(eps_sensor=450.0, eps_motor=300.0, sensor_space=space)
        f.score(raw, motors)
        sizes[space] = f.n_s
    assert sizes["distance"] != sizes["raw"]


def test_discretisation_centres_live_in_the_space(tmp_path):
    raw = _readings(5, 1200)
    m = np.random.default_rng(6).uniform(-1000, 1000, (1200, 2)).astype(np.float32)
    d = discretise(raw, m, eps_sensor=900.0, eps_motor=400.0, restarts=2, seed=3, sensor_space="log")
    oracle = discretise(_core.sensor_transform(raw, space="log"), m, eps_sensor=900.0, eps_motor=400.0, restarts=2,
                        seed=3, sensor_space="raw")
    assert d.sensor_centres.tobytes() == oracle.sensor_centres.tobytes() and d.n_s == oracle.n_s
    assert d.sensor_space == "log" and oracle.sensor_space == "raw"
    back = load_discretisation(save_discretisation(d, tmp_path / "d.npz"))
    assert back.sensor_space == "log" and back.ir_table == "webots2022"
