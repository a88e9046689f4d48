"""The simulator's IR tables through evite._core: a reading at each row of both tables and between rows, against the
tables written out here from their sources; the noise of a reading; worlds, rollouts and phase 1's config."""

import numpy as np
import pytest

from evite import _core, arenas
from evite.params import Config
from evite.evolution.run import rollout_spec

WEBOTS6 = [(0, 4095), (0.005, 3474), (0.01, 2211), (0.02, 676), (0.03, 306), (0.04, 164), (0.05, 90), (0.06, 56),
           (0.07, 34)]
#: Webots R2022 E-puckDistanceSensor.proto's lookupTable: distance (m), raw value, noise (fraction of the value)
WEBOTS2022 = [(0, 4095, 0.002), (0.005, 2133.33, 0.003), (0.01, 1465.73, 0.007), (0.015, 601.46, 0.0406),
              (0.02, 383.84, 0.01472), (0.03, 234.93, 0.0241), (0.04, 158.03, 0.0287), (0.05, 120, 0.04225),
              (0.06, 104.09, 0.03065), (0.07, 67.19, 0.04897)]
#: each table as (distance, value, noise) rows, Webots 6-7's noise-free
TABLES = {"webots2022": WEBOTS2022, "webots6": [(d, v, 0.0) for d, v in WEBOTS6]}


def _between(rows, d):
    """The table's value and noise at distance d: linear between rows, the last row beyond them."""
    ds, vs, ns = (np.array(c, float) for c in zip(*rows))
    return float(np.interp(d, ds, vs)), float(np.interp(d, ds, ns))


@pytest.mark.parametrize("table", TABLES)
def test_the_reading_at_each_row_is_the_rows_value_and_noise(table):
    for d, v, noise in TABLES[table]:
        assert _core.ir_lookup(d, ir_table=table) == (pytest.approx(v), pytest.approx(noise))


@pytest.mark.parametrize("table", TABLES)
def test_between_rows_the_reading_is_linear_in_distance_and_beyond_them_the_last_row(table):
    rows = TABLES[table]
    for (d0, _, _), (d1, _, _) in zip(rows, rows[1:]):
        for t in (0.1, 0.25, 0.5, 0.9):
            d = d0 + t * (d1 - d0)
            assert _core.ir_lookup(d, ir_table=table) == pytest.approx(_between(rows, d), rel=1e-9), (table, d)
    for d in (0.07, 0.071, 0.2, 5.0):
        assert _core.ir_lookup(d, ir_table=table) == pytest.approx(rows[-1][1:])


def _near_a_wall(table, noise=0.0):
    """A robot 2 cm from the east wall of a 1 m box, facing it, in a world of the given table and noise scale."""
    box = _core.parse_arena("evite-arena 1\nname box\nunits m\nbounds 0 0 1 1\ngrid 100\nstart 0.5 0.5 0\n"
                            "wall 0 0 1 0\nwall 1 0 1 1\nwall 1 1 0 1\nwall 0 1 0 0\n")
    w = _core.World(box, seed=4, ir_table=table, ir_noise_scale=noise)
    w.add_robot(_core.Pose(1.0 - _core.BODY_RADIUS - 0.02, 0.5, 0.3))
    return w


@pytest.mark.parametrize("table", TABLES)
def test_a_world_reads_the_table_at_each_rays_distance(table):
    w = _near_a_wall(table)
    dist = w.ray_distances(0)
    assert sum(d < 0.07 for d in dist) >= 3  # rays in range, between rows, and others beyond
    want = [_between(TABLES[table], d)[0] for d in dist]
    np.testing.assert_allclose(w.sense(0), want, rtol=1e-6, atol=1e-3)


def test_a_readings_noise_is_its_rows_fraction_of_the_value():
    w = _near_a_wall("webots2022", noise=1.0)
    dist = w.ray_distances(0)
    readings = np.array([w.sense(0) for _ in range(4000)])
    for k, d in enumerate(dist):
        value, noise = _between(WEBOTS2022, d)
        assert readings[:, k].mean() == pytest.approx(value, rel=0.01), (k, d)
        assert readings[:, k].std() / value == pytest.approx(noise, rel=0.1), (k, d)
    half = _near_a_wall("webots2022", noise=0.5)
    std = np.array([half.sense(0) for _ in range(4000)]).std(axis=0)
    np.testing.assert_allclose(std, 0.5 * readings.std(axis=0), rtol=0.12)  # ir_noise_scale multiplies the fraction


def test_the_default_table_is_webots2022_and_an_unknown_one_is_refused():
    assert _core.ir_lookup(0.015) == pytest.approx((601.46, 0.0406))
    with pytest.raises(ValueError, match="ir_table must be one of webots2022, webots6, got 'webots8'"):
        _core.ir_lookup(0.01, ir_table="webots8")


def test_worlds_and_rollouts_read_the_chosen_table():
    arena = arenas.load("easy")
    w = _core.World(arena, seed=1, ir_table="webots6")
    w.add_robot()
    got = w.sense(0)
    want = [_core.ir_lookup(d, ir_table="webots6")[0] for d in w.ray_distances(0)]
    np.testing.assert_allclose(got, want, atol=1e-3)
    g = np.zeros((1, _core.GENOME_SIZE), np.float32)
    r6 = _core.rollout_genomes(arena, g, np.array([3], np.uint64), steps=50, ir_table="webots6")
    r22 = _core.rollout_genomes(arena, g, np.array([3], np.uint64), steps=50)
    assert (r6["sensors"] == r6["sensors"][:, :, :1]).all()  # a still robot, noise-free: every step alike
    assert not (r22["sensors"] == r22["sensors"][:, :, :1]).all()
    s = _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=20, seed=2, record=True, ir_table="webots6")
    assert s["sensors"].max() <= 4095 and s["sensors"].min() >= 34


def test_phase1_config_carries_the_table_to_its_rollouts():
    assert Config().sim.ir_table == "webots2022" == _core.defaults()["world"]["ir_table"]
    c = Config().with_values({"sim.ir_table": "webots6", "sim.steps": 50, "phase1.eval_epochs": 2})
    spec = rollout_spec(c, "easy.arena", "")
    assert (spec.options["ir_table"], spec.steps, spec.epochs) == ("webots6", 50, 2)
    with pytest.raises(ValueError, match="ir_table' must be one of webots2022, webots6"):
        Config().with_values({"sim.ir_table": "webots5"})
