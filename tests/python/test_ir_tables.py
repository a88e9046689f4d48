"""The simulator's IR tables through evite._core: lookups, worlds, rollouts and phase 1's config."""

import numpy as np
import pytest

from evite import _core, arenas
from evite.params import Config
from evite.evolution.run import rollout_spec

WEBOTS6 = [(0, 4095), (0.005, 3474), (0.01, 2211), (0.02, 676), (0.03, 306), (0.04, 164), (0.05, 90), (0.06, 56),
           (0.07, 34)]


def test_webots6_lookup_is_its_table_noise_free():
    for d, v in WEBOTS6:
        assert _core.ir_lookup(d, ir_table="webots6") == (pytest.approx(v), 0.0)
    assert _core.ir_lookup(0.015, ir_table="webots6")[0] == pytest.approx(0.5 * (2211 + 676))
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
