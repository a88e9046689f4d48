"""The k-means discretisation of phase 2 (the paper's §3.2)."""

import numpy as np
import pytest

from evite import _core
from evite.phase2 import discretise as discretise_module
from evite.phase2.discretise import best_kmeans, discretisation_key, discretise, ensure_discretisation, epsilon_count
from evite.target import parse_target


def _vectors(seed=0, n=1500):
    rng = np.random.default_rng(seed)
    # sensor vectors in a few clumps of the raw IR range; motors in a few corners of the wheel square
    s = rng.choice([70.0, 400.0, 1500.0, 3000.0], size=(n, 8)) + rng.normal(0, 40, size=(n, 8))
    m = rng.choice([-1000.0, -300.0, 300.0, 1000.0], size=(n, 2)) + rng.normal(0, 30, size=(n, 2))
    return s.astype(np.float32), np.clip(m, -1000, 1000).astype(np.float32)


def _distortion(x, centres):
    d = ((x[:, None, :].astype(np.float64) - centres[None].astype(np.float64)) ** 2).sum(-1)
    return d.min(axis=1).sum()


@pytest.mark.slow
def test_k_is_the_epsilon_cluster_count_and_shapes_follow():
    s, m = _vectors()
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=3, seed=1, sensor_space="raw")
    assert d.n_s == epsilon_count(s, 450.0) and d.n_a == epsilon_count(m, 150.0)
    assert d.sensor_centres.shape == (d.n_s, 8) and d.sensor_centres.dtype == np.float32
    assert d.motor_centres.shape == (d.n_a, 2)
    assert d.box_lo.shape == d.box_hi.shape == (d.n_a, 2) and (d.box_lo <= d.box_hi).all()
    assert d.sensor_restart_distortions.shape == (3,)


def test_epsilon_count_on_hand_made_vectors():
    v = np.array([[0, 0], [1, 0], [5, 0], [5.5, 0], [0, 0.5]], np.float32)
    # 0 opens, 1 joins (1 <= 2), 5 opens, 5.5 joins, (0, .5) joins the first
    assert epsilon_count(v, 2.0) == 2
    assert epsilon_count(v, 0.4) == 5


def test_the_lowest_distortion_restart_is_kept():
    s, _ = _vectors(3)
    centres, labels, distortions = best_kmeans(s, 12, restarts=6, seed=5)
    kept = _distortion(s, centres)
    assert kept == pytest.approx(distortions.min(), rel=1e-4)
    assert (kept <= distortions * (1 + 1e-4)).all()
    assert distortions.max() > distortions.min()  # the restarts did differ, so the choice mattered
    # labels are the nearest centres
    d = ((s[:, None, :] - centres[None]) ** 2).sum(-1)
    assert (labels == d.argmin(axis=1)).mean() > 0.999


def test_restarts_on_a_pool_of_workers_keep_the_result_of_one_process(capsys):
    # the restarts finish in any order on two workers: the same distortions in restart order, the same centres
    # and labels, and a bar that counts every restart
    from evite.executors import ProcessExecutor

    s, _ = _vectors(3)
    here = best_kmeans(s, 12, restarts=6, seed=5)
    with ProcessExecutor(workers=2) as pool:
        there = best_kmeans(s, 12, restarts=6, seed=5, executor=pool, progress="k-means sensors, k=12")
    for a, b in zip(here, there):
        np.testing.assert_array_equal(a, b)
        assert a.dtype == b.dtype
    assert "k-means sensors, k=12" in capsys.readouterr().err


@pytest.mark.slow
def test_same_seed_same_discretisation_other_seed_other_restarts():
    s, m = _vectors(4)
    a = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=9)
    b = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=9)
    c = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=10)
    np.testing.assert_array_equal(a.sensor_centres, b.sensor_centres)
    np.testing.assert_array_equal(a.motor_centres, b.motor_centres)
    assert not np.array_equal(a.sensor_restart_distortions, c.sensor_restart_distortions)


def test_every_motor_cluster_box_holds_its_members():
    s, m = _vectors(6)
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=0)
    nearest = ((m[:, None, :] - d.motor_centres[None]) ** 2).sum(-1).argmin(axis=1)
    for j in range(d.n_a):
        members = m[nearest == j]
        assert (members >= d.box_lo[j] - 1e-3).all() and (members <= d.box_hi[j] + 1e-3).all()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"sensors": np.zeros((10, 7))}, r"sensors must have shape \(n, 8\)"),
        ({"sensors": np.zeros((10, 9))}, r"sensors must have shape \(n, 8\)"),
        ({"sensors": np.zeros((10, 8, 1))}, r"sensors must have shape \(n, 8\)"),
        ({"sensors": np.zeros(80)}, r"sensors must have shape \(n, 8\)"),
        ({"motors": np.zeros((11, 2))}, "as many rows, got 10 and 11"),
        ({"motors": np.zeros((9, 2))}, "as many rows, got 10 and 9"),
        ({"sensors": np.full((10, 8), np.nan)}, "sensors has non-finite"),
        ({"eps_motor": 0.0}, "eps_sensor and eps_motor must be > 0, got 10.0 and 0.0"),
        ({"eps_motor": -1.0}, "eps_sensor and eps_motor must be > 0, got 10.0 and -1.0"),
        ({"eps_sensor": 0.0}, "eps_sensor and eps_motor must be > 0, got 0.0 and 150.0"),
        ({"eps_sensor": -1.0}, "eps_sensor and eps_motor must be > 0, got -1.0 and 150.0"),
        ({"restarts": 0}, "restarts must be >= 1"),
        ({"max_sensor_clusters": 1}, "exceed the controller's capacity of 1"),
        ({"sensors": np.zeros((0, 8)), "motors": np.zeros((0, 2))}, "sensors is empty"),
    ],
)
def test_bad_input_is_refused(kwargs, message):
    s, m = _vectors(n=10)
    args = {"sensors": s, "motors": m, "eps_motor": 150.0, "restarts": 1, "seed": 0, "eps_sensor": 10.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        discretise(**args)


def test_an_epsilon_below_one_is_an_epsilon():
    # any epsilon above 0 is accepted (the log and distance spaces' units are small): 10 distinct vectors, 10 clusters
    s, m = _vectors(n=10)
    d = discretise(s, m, eps_sensor=0.5, eps_motor=0.5, restarts=1, seed=0)
    assert (d.n_s, d.n_a) == (10, 10)


def test_host_capacities_cover_the_cluster_counts_measured_on_full_archives():
    # docs/evolution.md: n_s of K up to about 1,170 at the paper's sensor epsilon, n_a up to 32 by calibration
    assert _core.Controller.MAX_SENSOR_CLUSTERS >= 1024
    assert _core.Controller.MAX_ACTION_CLUSTERS >= 32


def test_a_saved_discretisation_loads_identically_and_a_foreign_file_is_refused(tmp_path):
    from evite.phase2.discretise import load_discretisation, save_discretisation

    s, m = _vectors(8)
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=1)
    back = load_discretisation(save_discretisation(d, tmp_path / "d.npz"))
    for name in ("sensor_centres", "motor_centres", "box_lo", "box_hi", "sensor_restart_distortions"):
        np.testing.assert_array_equal(getattr(back, name), getattr(d, name))
    assert (back.n_s, back.n_a, back.eps_motor) == (d.n_s, d.n_a, d.eps_motor)
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match="other.npz: not a discretisation file"):
        load_discretisation(tmp_path / "other.npz")
    # a file written before a field with a default existed reads it at its default; one missing any other is refused
    with np.load(tmp_path / "d.npz") as z:
        fields = {k: z[k] for k in z.files}
    np.savez(tmp_path / "old.npz", **{k: v for k, v in fields.items() if k not in ("sensor_space", "ir_table")})
    old = load_discretisation(tmp_path / "old.npz")
    assert (old.sensor_space, old.ir_table) == ("raw", "webots2022") and old.n_s == d.n_s
    np.savez(tmp_path / "short.npz", **{k: v for k, v in fields.items() if k != "n_s"})
    with pytest.raises(ValueError, match=r"short.npz: not a discretisation file: key\(s\) n_s missing"):
        load_discretisation(tmp_path / "short.npz")


def test_k_at_the_controllers_capacity_fits_and_nothing_is_printed_unless_asked(capfd):
    s, m = _vectors(n=200)
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=1, seed=0)
    again = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=1, seed=0, max_sensor_clusters=d.n_s,
                       max_motor_clusters=d.n_a)
    assert (again.n_s, again.n_a) == (d.n_s, d.n_a)
    assert capfd.readouterr().err == ""
    # asked, a bar per space names it and its k, and counts its restarts
    discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=0, progress=True)
    err = capfd.readouterr().err
    assert f"k-means sensors, k={d.n_s}" in err and f"k-means motors, k={d.n_a}" in err and "2/2" in err


def test_on_equal_distortions_the_first_restart_is_kept():
    from sklearn.cluster import KMeans

    v = np.array([[0, 0], [10, 0], [0, 10], [10, 10]], np.float32)  # k = 4 points: every restart has distortion 0
    seeds = np.random.SeedSequence(5).generate_state(4)
    each = [KMeans(n_clusters=4, n_init=1, init="k-means++", random_state=int(x)).fit(v).cluster_centers_ for x in seeds]
    assert any(not np.array_equal(each[0], e) for e in each[1:])  # the restarts order the centres differently
    centres, _, distortions = best_kmeans(v, 4, restarts=4, seed=5)
    assert (distortions == 0).all()
    np.testing.assert_array_equal(centres, each[0].astype(np.float32))


_DISCRETISE_AND_PRINT_BYTES = """
import hashlib, numpy as np
from evite.phase2.discretise import discretise
rng = np.random.default_rng(0)
n = 2000
s = (rng.choice([70.0, 400.0, 1500.0, 3000.0], size=(n, 8)) + rng.normal(0, 300, size=(n, 8))).astype(np.float32)
m = rng.uniform(-1000, 1000, size=(n, 2)).astype(np.float32)
d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=3, seed=1)
h = hashlib.sha256()
for a in (d.sensor_centres, d.motor_centres, d.box_lo, d.box_hi, d.sensor_restart_distortions, d.motor_restart_distortions):
    h.update(np.ascontiguousarray(a).tobytes())
print(h.hexdigest())
"""


@pytest.mark.slow
def test_discretisation_is_the_same_bytes_under_one_and_two_threads():
    # scikit-learn's k-means sums centres per thread chunk: without the
    # one-thread pin these vectors give other centres under 1 and 2 threads
    import os
    import subprocess
    import sys

    digests = {}
    for threads in ("1", "2"):
        env = dict(os.environ, OMP_NUM_THREADS=threads, OPENBLAS_NUM_THREADS=threads, MKL_NUM_THREADS=threads)
        r = subprocess.run([sys.executable, "-c", _DISCRETISE_AND_PRINT_BYTES], env=env, capture_output=True, text=True,
                           check=True)
        digests[threads] = r.stdout.strip()
    assert len(digests["1"]) == 64
    assert digests["1"] == digests["2"]


def test_kmeans_points_are_the_vectors_the_distinct_vectors_or_the_epsilon_centres():
    from evite.phase2.discretise import kmeans_points

    v = np.array([[0, 0], [1, 0], [0, 0], [5, 0], [5.5, 0], [1, 0]], np.float32)
    clusters = _core.EpsilonClusters(2, 2.0)
    clusters.assign(v)
    assert kmeans_points(v, "vectors", clusters) is v
    np.testing.assert_array_equal(kmeans_points(v, "unique", clusters), [[0, 0], [1, 0], [5, 0], [5.5, 0]])
    np.testing.assert_array_equal(kmeans_points(v, "eps_centres", clusters), [[0, 0], [5, 0]])  # the founders
    for wrong in ("weighted", "centres"):  # a wrong name before the right ones in order, and after
        with pytest.raises(ValueError, match="kmeans_input must be"):
            kmeans_points(v, wrong, clusters)
    # a name read from a file is not the literal's object
    np.testing.assert_array_equal(kmeans_points(v, "".join(["uni", "que"]), clusters), kmeans_points(v, "unique", clusters))
    np.testing.assert_array_equal(kmeans_points(v, "".join(["eps_", "centres"]), clusters), [[0, 0], [5, 0]])


def test_kmeans_over_epsilon_centres_gives_a_sparse_region_as_much_room_as_a_dense_one():
    # 1,000 vectors near one reading, 20 spread along a line far from it: over every vector k-means puts most
    # centres in the dense clump; over the epsilon-centres each stretch of the line weighs as much as the clump
    rng = np.random.default_rng(2)
    dense = (2000 + rng.normal(0, 30, (1000, 8))).astype(np.float32)
    line = np.zeros((20, 8), np.float32)
    line[:, 0] = np.linspace(0, 1900, 20)
    s = np.concatenate([dense, line])
    m = rng.uniform(-1000, 1000, (s.shape[0], 2)).astype(np.float32)
    far = {}
    for how in ("vectors", "eps_centres"):
        d = discretise(s, m, eps_sensor=200.0, eps_motor=500.0, restarts=2, seed=1, kmeans_input=how,
                       target=parse_target("6x4x50x10"), sensor_space="raw")
        far[how] = int((np.abs(d.sensor_centres - 2000).max(axis=1) > 300).sum())
        assert d.n_s == 6
    assert far["eps_centres"] > far["vectors"]


def test_a_discretisations_key_hashes_the_archive_and_what_k_means_reads(tmp_path):
    import hashlib

    from evite.params import Config, from_toml_text, to_toml

    archive = tmp_path / "archive.npz"
    archive.write_bytes(bytes(range(256)) * 5000)  # more than one read of the file
    config = Config()
    c = config.clusters
    fields = (c.sensor_space, c.eps_sensor, c.eps_motor, c.restarts, c.target, config.seed)
    # over every vector, the key is the one it was before kmeans_input existed; the others name their input
    want = hashlib.sha256(archive.read_bytes() + repr(fields).encode()).hexdigest()[:16]
    assert discretisation_key(archive, config) == want
    for how in ("unique", "eps_centres"):
        other = hashlib.sha256(archive.read_bytes() + repr(fields + (how,)).encode()).hexdigest()[:16]
        assert discretisation_key(archive, config.with_values({"clusters.kmeans_input": how})) == other
    # and read from a config file, whose names are not the literals' objects
    assert discretisation_key(archive, from_toml_text(to_toml(config))) == want


@pytest.mark.parametrize("change", [{"clusters.sensor_space": "log"}, {"clusters.sensor_space": "distance"},
                                    {"sim.ir_table": "webots6"}])
def test_an_archive_is_not_discretised_in_another_space_or_table_than_it_was_made_in(tmp_path, change):
    from evite.evolution.archive import Archive
    from evite.params import Config

    s, m = _vectors(n=20)
    Archive(sensors=s.reshape(1, 1, 20, 8), motors=m.reshape(1, 1, 20, 2), collisions=np.zeros((1, 1)),
            genomes=np.zeros((1, 112)), fitness=np.zeros(1), seeds=np.zeros(1, np.uint64), eps_sensor=450.0,
            eps_motor=150.0, n_s=1, n_a=1, arena="easy", sensor_space="raw", ir_table="webots2022").save(
        tmp_path / "archive.npz")
    (field, value), = change.items()
    with pytest.raises(ValueError, match=f"archive.npz: the archive of another phase 1: it records {field} = '.*', "
                                         f"the config has '{value}'"):
        ensure_discretisation(tmp_path, Config().with_values({"clusters.sensor_space": "raw", **change,
                                                             "clusters.restarts": 1, "phase1.parents": 1,
                                                             "phase1.archive_epochs": 1}))
    assert [p.name for p in tmp_path.iterdir()] == ["archive.npz"]


def test_a_discretisation_is_frozen_short_to_print_and_never_unpickled(tmp_path):
    import dataclasses

    from evite.phase2.discretise import load_discretisation, save_discretisation

    s, m = _vectors(n=50)
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.n_s = 3
    assert "restart_distortions" not in repr(d) and "n_s=" in repr(d)
    save_discretisation(d, tmp_path / "d.npz")
    with np.load(tmp_path / "d.npz") as z:
        fields = {k: z[k] for k in z.files}
    np.savez(tmp_path / "pickled.npz", **{**fields, "sensor_space": np.array(["raw"], dtype=object)})
    with pytest.raises(ValueError, match="pickled.npz: key 'sensor_space' holds pickled objects, which evite never reads"):
        load_discretisation(tmp_path / "pickled.npz")


def test_a_saved_discretisation_is_read_under_its_own_config_and_refused_under_another_or_miscounted(tmp_path):
    import re

    from evite.phase2.discretise import load_discretisation, save_discretisation
    from evite.params import Config

    s, m = _vectors(n=200)
    d = discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=1, sensor_space="raw")
    save_discretisation(d, tmp_path / "d.npz")
    config = Config().with_values({"clusters.eps_sensor": 450.0, "clusters.eps_motor": 150.0, "clusters.restarts": 2,
                                   "clusters.sensor_space": "raw", "sim.ir_table": "webots2022"})
    back = load_discretisation(tmp_path / "d.npz", config=config)
    np.testing.assert_array_equal(back.sensor_centres, d.sensor_centres)
    # a value above the file's or below it: each refused, naming the field, the file's value and the config's
    for k, v, recorded in (("clusters.eps_sensor", 900.0, 450.0), ("clusters.eps_sensor", 300.0, 450.0),
                           ("clusters.eps_motor", 75.0, 150.0), ("clusters.eps_motor", 300.0, 150.0),
                           ("clusters.sensor_space", "distance", "raw"), ("sim.ir_table", "webots6", "webots2022")):
        other = config.with_values({k: v})
        with pytest.raises(ValueError, match=re.escape(f"made under another config: it records {k} = {recorded!r}, "
                                                       f"the config has {v!r}")):
            load_discretisation(tmp_path / "d.npz", config=other)
    # counts that are not those of the centres, one above or one below in either
    with np.load(tmp_path / "d.npz") as z:
        fields = {k: z[k] for k in z.files}
    assert d.n_s > 2 and d.n_a > 2
    for key in ("n_s", "n_a"):
        for delta in (1, -1):
            name = f"{key}{delta:+d}.npz"
            np.savez(tmp_path / name, **{**fields, key: np.array(int(fields[key]) + delta)})
            n_s, n_a = d.n_s + delta * (key == "n_s"), d.n_a + delta * (key == "n_a")
            with pytest.raises(ValueError, match=re.escape(f"{name}: records n_s {n_s}, n_a {n_a} for {d.n_s} sensor "
                                                           f"and {d.n_a} motor centres")):
                load_discretisation(tmp_path / name)
    # a sampling box may be flat in a dimension (its corners equal), not upside down
    flat_hi = fields["box_hi"].copy()
    flat_hi[0, 0] = fields["box_lo"][0, 0]
    np.savez(tmp_path / "flat.npz", **{**fields, "box_hi": flat_hi})
    np.testing.assert_array_equal(load_discretisation(tmp_path / "flat.npz").box_hi, flat_hi)
    upside_down = fields["box_lo"].copy()
    upside_down[0, 0] = fields["box_hi"][0, 0] + 1.0
    np.savez(tmp_path / "upside.npz", **{**fields, "box_lo": upside_down})
    with pytest.raises(ValueError, match="upside.npz: holds a sampling box whose lower corner is above its upper one"):
        load_discretisation(tmp_path / "upside.npz")


def test_a_discretisation_is_cached_beside_its_archive_read_back_silently_and_computed_again_when_damaged(tmp_path,
                                                                                                       capfd):
    from evite.evolution.archive import Archive
    from evite.phase2.discretise import discretisation_path
    from evite.params import Config

    s, m = _vectors(n=200)
    Archive(sensors=s.reshape(1, 1, 200, 8), motors=m.reshape(1, 1, 200, 2), collisions=np.zeros((1, 1)),
            genomes=np.zeros((1, 112)), fitness=np.zeros(1), seeds=np.zeros(1, np.uint64), eps_sensor=450.0,
            eps_motor=150.0, n_s=1, n_a=1, arena="easy", sensor_space="raw", ir_table="webots2022").save(
        tmp_path / "archive.npz")
    config = Config().with_values({"clusters.restarts": 1, "phase1.parents": 1, "phase1.archive_epochs": 1,
                                   "clusters.sensor_space": "raw", "sim.ir_table": "webots2022"})
    path, d = ensure_discretisation(tmp_path, config)
    assert path == discretisation_path(tmp_path, config) and path.is_file()
    assert capfd.readouterr().err == ""  # no bar unless asked, and nothing said of a cache that was not there
    # the second call reads the cache: the file is not written again
    stamp = (path.stat().st_ino, path.stat().st_mtime_ns)
    again_path, again = ensure_discretisation(tmp_path, config)
    assert again_path == path and (path.stat().st_ino, path.stat().st_mtime_ns) == stamp
    np.testing.assert_array_equal(again.sensor_centres, d.sensor_centres)
    assert capfd.readouterr().err == ""
    # a damaged cache is computed again, and said so in one line naming it
    path.write_bytes(b"not an npz")
    _, fresh = ensure_discretisation(tmp_path, config)
    err = capfd.readouterr().err
    assert err.startswith(f"evite: {path}: ") and err.endswith("; it is a cache: computing it again\n")
    assert err.count("\n") == 1
    np.testing.assert_array_equal(fresh.sensor_centres, d.sensor_centres)


def test_each_restart_is_one_k_means_plus_plus_run_on_one_thread_whatever_the_callers_threads():
    # scikit-learn's Lloyd iterations sum the centres per thread chunk: on these vectors one thread and two give other
    # distortions, and best_kmeans pins one inside whatever limit its caller set
    from sklearn.cluster import KMeans
    from threadpoolctl import threadpool_limits

    rng = np.random.default_rng(0)
    v = (rng.choice([70.0, 400.0, 1500.0, 3000.0], size=(2000, 8)) + rng.normal(0, 300, size=(2000, 8))).astype(np.float32)
    seeds = np.random.SeedSequence(1).generate_state(3)

    def each(threads):
        with threadpool_limits(limits=threads):
            return [KMeans(n_clusters=24, n_init=1, init="k-means++", random_state=int(x)).fit(v) for x in seeds]

    one, two = each(1), each(2)
    assert [r.inertia_ for r in one] != [r.inertia_ for r in two]
    with threadpool_limits(limits=2):
        centres, labels, distortions = best_kmeans(v, 24, restarts=3, seed=1)
    assert distortions.tolist() == [r.inertia_ for r in one]
    best = one[int(np.argmin(distortions))]
    np.testing.assert_array_equal(centres, best.cluster_centers_.astype(np.float32))
    np.testing.assert_array_equal(labels, best.labels_)


def test_a_named_test_point_is_reached_after_each_restart_and_none_without_a_name(monkeypatch):
    reached = []
    monkeypatch.setattr(discretise_module, "reach", reached.append)
    s, m = _vectors()
    discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=0)
    best_kmeans(s, 4, restarts=2, seed=5)
    assert reached == []
    discretise(s, m, eps_sensor=450.0, eps_motor=150.0, restarts=2, seed=0, point="kmeans")
    assert reached == ["kmeans:sensors:1", "kmeans:sensors:2", "kmeans:motors:1", "kmeans:motors:2"]
