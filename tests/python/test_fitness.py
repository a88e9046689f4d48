"""The curiosity fitness: entropy of sensori-motor states and ε-clusters."""

import math

import numpy as np
import pytest

from evite import _core
from evite.evolution.fitness import SensorimotorFitness, entropy


def test_constant_stream_scores_zero():
    assert entropy(np.full(500, 4), np.full(500, 1)) == 0.0


@pytest.mark.parametrize("k", [2, 5, 12])
def test_even_spread_over_k_states_scores_ln_k(k):
    t = np.arange(60 * k)
    assert entropy(t % k, np.zeros_like(t)) == pytest.approx(math.log(k), abs=1e-12)
    # the same k states spread over both coordinates
    s, a = (t % k) // 2, (t % k) % 2
    n_states = len(set(zip(s.tolist(), a.tolist())))
    assert entropy(s, a) == pytest.approx(math.log(n_states), abs=1e-12)


def test_entropy_counts_pairs_not_each_coordinate():
    # 2 sensor and 2 motor labels, but only the states (0, 0) and (1, 1): ln 2, not ln 4
    assert entropy([0, 1, 0, 1], [0, 1, 0, 1]) == pytest.approx(math.log(2))


def test_epsilon_clustering_of_hand_made_vectors_gives_expected_centres():
    c = _core.EpsilonClusters(2, 1.0)
    pts = np.array([[0, 0], [0.5, 0], [3, 0], [1.5, 0], [2.2, 0], [0, 0.9], [10, 10]], np.float32)
    assert c.assign(pts).tolist() == [0, 0, 1, 2, 2, 0, 3]
    np.testing.assert_array_equal(c.centres, [[0, 0], [3, 0], [1.5, 0], [10, 10]])
    # nearest() adds nothing
    assert c.nearest(np.array([[9, 9]], np.float32)).tolist() == [3]
    assert c.size == 4


def test_clusters_persist_across_calls_in_order():
    one = _core.EpsilonClusters(1, 1.0)
    one.assign(np.array([[0], [5]], np.float32))
    labels = one.assign(np.array([[0.2], [2.5], [5.1]], np.float32))
    assert labels.tolist() == [0, 2, 1]


def test_score_uses_mean_of_per_epoch_entropy():
    # genome 0: epoch 0 constant, epoch 1 alternating between two far sensor vectors
    s = np.zeros((1, 2, 4, 8), np.float32)
    s[0, 1, 1::2, 0] = 4000.0
    m = np.zeros((1, 2, 4, 2), np.float32)
    f = SensorimotorFitness(eps_sensor=450, eps_motor=400)
    fit = f.score(s, m)
    assert fit.tolist() == pytest.approx([0.5 * math.log(2)])
    assert (f.n_s, f.n_a) == (2, 1)


def test_restored_clusters_continue_identically():
    rng = np.random.default_rng(3)
    s = rng.uniform(0, 4095, (3, 1, 50, 8)).astype(np.float32)
    m = rng.uniform(-1000, 1000, (3, 1, 50, 2)).astype(np.float32)
    a = SensorimotorFitness(eps_sensor=1500, eps_motor=300, clusters="run", sensor_space="raw")  # run-long clusters
    a.score(s[:1], m[:1])
    b = SensorimotorFitness.from_state(a.state())
    np.testing.assert_array_equal(a.score(s[1:], m[1:]), b.score(s[1:], m[1:]))
    np.testing.assert_array_equal(a.sensor_clusters.centres, b.sensor_clusters.centres)


def test_shapes_are_checked_with_a_message():
    f = SensorimotorFitness(eps_sensor=450, eps_motor=400)
    with pytest.raises(ValueError, match=r"sensors must have shape \(N, E, T, 8\), got \(2, 3, 7\)"):
        f.score(np.zeros((2, 3, 7), np.float32), np.zeros((2, 3, 7, 2), np.float32))
    with pytest.raises(ValueError, match=r"motors must have shape \(2, 1, 5, 2\)"):
        f.score(np.zeros((2, 1, 5, 8), np.float32), np.zeros((2, 1, 4, 2), np.float32))
    arena = _core.parse_arena(_EASY_TEXT(), "easy")
    with pytest.raises(ValueError, match=r"genomes must have shape \(N, 112\), got \(3, 111\)"):
        _core.rollout_genomes(arena, np.zeros((3, 111), np.float32), np.zeros(3, np.uint64))
    with pytest.raises(ValueError, match=r"seeds must have shape \(3,\)"):
        _core.rollout_genomes(arena, np.zeros((3, 112), np.float32), np.zeros(2, np.uint64))


def test_neural_controller_runs_in_the_simulator():
    g = np.zeros(_core.GENOME_SIZE, np.float32)
    g[90 + 10] = g[90 + 11 + 10] = 1.0  # both output biases: drive straight ahead
    c = _core.NeuralController(g)
    assert c.act(np.full(8, 67.19, np.float32)) == pytest.approx([1000 * math.tanh(1)] * 2, rel=1e-5)
    arena = _core.parse_arena(_EASY_TEXT(), "easy")
    r = _core.simulate(arena, c, epochs=1, steps=100, seed=0, record=True)
    assert r["motors"].shape == (1, 100, 2)
    rolled = _core.rollout_genomes(arena, g[None], np.array([0], np.uint64), steps=100)
    np.testing.assert_array_equal(rolled["motors"], r["motors"][None])
    np.testing.assert_array_equal(rolled["sensors"], r["sensors"][None])


def _EASY_TEXT():
    from evite.arenas import resolve_arena

    return resolve_arena("easy").read_text()


def test_phase1_entropies_of_a_hand_made_trajectory():
    s = np.array([0, 0, 0, 0, 1, 1, 2, 2], np.int32)
    a = np.array([0, 1, 0, 1, 0, 0, 0, 0], np.int32)
    h_s = 1.5 * np.log(2.0)
    h_a = -(0.75 * np.log(0.75) + 0.25 * np.log(0.25))
    assert _core.phase1_entropy(s, a, entropy="pairs") == pytest.approx(np.log(4.0), abs=1e-12)
    assert _core.phase1_entropy(s, a, entropy="sensor") == pytest.approx(h_s, abs=1e-12)
    assert _core.phase1_entropy(s, a, entropy="sum") == pytest.approx(h_s + h_a, abs=1e-12)
    with pytest.raises(ValueError, match="entropy must be one of pairs, sensor, sum, got 'joint'"):
        _core.phase1_entropy(s, a, entropy="joint")


def test_fitness_takes_the_configured_entropy():
    # two genomes of one epoch of 4 steps; sensors in 2 far-apart places, motors in 2 corners
    sensors = np.zeros((2, 1, 4, 8), np.float32)
    sensors[0, 0, 2:, 0] = 4000.0
    motors = np.zeros((2, 1, 4, 2), np.float32)
    motors[:, 0, 1::2] = 1000.0
    got = {}
    for kind in ("pairs", "sensor", "sum"):
        got[kind] = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, entropy=kind).score(sensors, motors)
    # genome 0: sensor 0 0 1 1, motor 0 1 0 1: pairs ln 4, sensor ln 2, sum 2 ln 2; genome 1: sensor constant
    np.testing.assert_allclose(got["pairs"], [np.log(4), np.log(2)], atol=1e-12)
    np.testing.assert_allclose(got["sensor"], [np.log(2), 0.0], atol=1e-12)
    np.testing.assert_allclose(got["sum"], [2 * np.log(2), np.log(2)], atol=1e-12)
    with pytest.raises(ValueError, match="entropy must be one of"):
        SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, entropy="joint")


def test_the_fitness_takes_its_parameters_by_keyword_only():
    with pytest.raises(TypeError, match="positional"):
        SensorimotorFitness(450, 400)


def test_each_genomes_own_clusters_score_it_as_fresh_clusters_would_and_keep_nothing():
    # the oracle: a fresh run-long fitness per genome; the genome mode's counts are the most one genome made
    # genome 0 founds clusters at 0 and 1000 on ps0; genome 1's 400 and 600 join those two under run-long
    # clusters (two states), but are one cluster of its own (one state); genomes 2 and 3 at random
    rng = np.random.default_rng(5)
    sensors = rng.choice([0.0, 900.0, 2000.0, 4000.0], size=(4, 2, 50, 8)).astype(np.float32)
    sensors[:2] = 0.0
    sensors[0, :, ::2, 0], sensors[0, :, 1::2, 0] = 0.0, 1000.0
    sensors[1, :, ::2, 0], sensors[1, :, 1::2, 0] = 400.0, 600.0
    motors = rng.choice([-800.0, 0.0, 800.0], size=(4, 2, 50, 2)).astype(np.float32)
    motors[:2] = 0.0
    # in raw units, as the readings above are
    own = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, entropy="pairs", clusters="genome",
                              sensor_space="raw")
    got = own.score(sensors, motors)
    want, counts = [], []
    for k in range(4):
        fresh = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, entropy="pairs", clusters="run",
                                    sensor_space="raw")
        want.append(fresh.score(sensors[k:k + 1], motors[k:k + 1])[0])
        counts.append((fresh.n_s, fresh.n_a))
    np.testing.assert_array_equal(got, want)
    assert (own.n_s, own.n_a) == tuple(np.max(counts, axis=0))
    # scoring the same genomes again gives the same fitness (nothing carries over), unlike run-long clusters
    np.testing.assert_array_equal(own.score(sensors, motors), got)
    shared = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, entropy="pairs", clusters="run",
                                 sensor_space="raw").score(sensors, motors)
    assert got[1] == 0.0 and shared[1] == pytest.approx(math.log(2)) and shared[0] == got[0] == pytest.approx(math.log(2))
    restored = SensorimotorFitness.from_state(own.state())
    assert restored.clusters == "genome" and (restored.n_s, restored.n_a) == (own.n_s, own.n_a)
    with pytest.raises(ValueError, match="clusters must be one of run, genome"):
        SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, clusters="lineage")


def test_a_genomes_own_clusters_count_none_before_a_batch_nor_after_an_empty_one():
    own = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, clusters="genome", sensor_space="raw")
    assert (own.n_s, own.n_a) == (0, 0)
    rng = np.random.default_rng(2)
    own.score(rng.choice([0.0, 2000.0], size=(2, 1, 20, 8)).astype(np.float32),
              rng.choice([-800.0, 800.0], size=(2, 1, 20, 2)).astype(np.float32))
    assert own.n_s > 1 and own.n_a > 1
    assert own.score(np.zeros((0, 1, 20, 8), np.float32), np.zeros((0, 1, 20, 2), np.float32)).shape == (0,)
    assert (own.n_s, own.n_a) == (0, 0)  # the last generation had no genome


@pytest.mark.parametrize("sensors, motors, says", [
    ((2, 1, 5, 8, 1), (2, 1, 5, 2), r"sensors must have shape \(N, E, T, 8\), got \(2, 1, 5, 8, 1\)"),
    ((2, 1, 5, 9), (2, 1, 5, 2), r"sensors must have shape \(N, E, T, 8\), got \(2, 1, 5, 9\)"),
    ((2, 1, 5, 7), (2, 1, 5, 2), r"sensors must have shape \(N, E, T, 8\), got \(2, 1, 5, 7\)"),
    ((2, 1, 5, 8), (2, 1, 5, 3), r"motors must have shape \(2, 1, 5, 2\), got \(2, 1, 5, 3\)"),
    ((2, 1, 5, 8), (2, 1, 5, 1), r"motors must have shape \(2, 1, 5, 2\), got \(2, 1, 5, 1\)"),
])
def test_a_batch_scored_genome_by_genome_is_refused_whole_in_the_cores_words(sensors, motors, says):
    own = SensorimotorFitness(eps_sensor=450.0, eps_motor=150.0, clusters="genome", sensor_space="raw")
    with pytest.raises(ValueError, match=says):
        own.score(np.zeros(sensors, np.float32), np.zeros(motors, np.float32))
