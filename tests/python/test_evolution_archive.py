"""The archive K as saved and loaded: every field as written, its vectors in genome, epoch, step order, and the refusals
of a missing file and of a config passed by position (evite.evolution.archive)."""

import numpy as np
import pytest

from evite.evolution.archive import Archive, load_archive


def _archive(m=2, e=3, t=4):
    rng = np.random.default_rng(0)
    return Archive(
        sensors=rng.uniform(0, 4000, (m, e, t, 8)).astype(np.float32),
        motors=rng.uniform(-1000, 1000, (m, e, t, 2)).astype(np.float32),
        collisions=np.arange(m * e).reshape(m, e), genomes=rng.normal(size=(m, 112)).astype(np.float32),
        fitness=np.linspace(1.0, 2.0, m), seeds=np.arange(10, 10 + m, dtype=np.uint64), eps_sensor=450.0,
        eps_motor=150.0, n_s=17, n_a=5, arena="graph", sensor_space="distance", ir_table="webots2022")


def test_an_archive_loads_as_it_was_saved(tmp_path):
    a = _archive()
    a.save(tmp_path / "archive.npz")
    b = load_archive(tmp_path / "archive.npz")
    for k in ("sensors", "motors", "collisions", "genomes", "fitness", "seeds"):
        np.testing.assert_array_equal(getattr(b, k), getattr(a, k))
    assert (b.eps_sensor, b.eps_motor, b.n_s, b.n_a) == (450.0, 150.0, 17, 5)
    assert (b.arena, b.sensor_space, b.ir_table) == ("graph", "distance", "webots2022")


def test_the_vectors_of_an_archive_run_genome_by_genome_then_epoch_then_step():
    a = _archive(m=2, e=3, t=4)
    s, m = a.sensor_vectors, a.motor_vectors
    assert s.shape == (24, 8) and m.shape == (24, 2)
    for g in range(2):
        for e in range(3):
            for t in range(4):
                row = (g * 3 + e) * 4 + t
                np.testing.assert_array_equal(s[row], a.sensors[g, e, t])
                np.testing.assert_array_equal(m[row], a.motors[g, e, t])
    one = _archive(m=1, e=1, t=1)
    assert one.sensor_vectors.shape == (1, 8) and one.motor_vectors.shape == (1, 2)


def test_a_missing_archive_is_named_and_the_config_is_keyword_only(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such archive"):
        load_archive(tmp_path / "nothing.npz")
    _archive().save(tmp_path / "archive.npz")
    with pytest.raises(TypeError):
        load_archive(tmp_path / "archive.npz", None)
