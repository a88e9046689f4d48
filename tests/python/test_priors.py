"""The priors EvITE's tables may be filled from (evite.phase2.priors): as many trajectories as K, of the robot
the prior names, in the phase-1 run's world; a run reads the prior its config names."""

import numpy as np
import pytest

from evite import _core, arenas
from evite.evolution.archive import load_archive
from evite.executors import LocalExecutor
from evite.evolution.run import run_evolution
from evite.phase2.priors import prior_trajectories
from evite.params import Config

SMALL = Config().with_values({"seed": 6, "sim.steps": 200, "phase1.generations": 2, "phase1.parents": 2,
                              "phase1.offspring": 4, "phase1.archive_epochs": 2, "sim.motor_noise": 0.0})


@pytest.fixture(scope="module")
def phase1(tmp_path_factory):
    out = tmp_path_factory.mktemp("p1")
    with LocalExecutor() as ex:
        run_evolution(SMALL, out, executor=ex, progress=False)
    return out


def test_each_prior_holds_as_many_trajectories_as_k_of_its_own_robot(phase1):
    k = load_archive(phase1 / "archive.npz")
    s, m = prior_trajectories(phase1, "curiosity")
    np.testing.assert_array_equal(s, k.sensors) and np.testing.assert_array_equal(m, k.motors)
    for prior in ("braitenberg", "random"):
        s, m = prior_trajectories(phase1, prior)
        assert s.shape == k.sensors.shape and m.shape == k.motors.shape and s.dtype == np.float32
        # the same prior twice is the same bytes; the two robots differ from K and from each other
        s2, m2 = prior_trajectories(phase1, prior)
        assert s.tobytes() == s2.tobytes() and m.tobytes() == m2.tobytes()
        assert not np.array_equal(m, k.motors)
    # the avoider's wheel speeds are its own rule of its readings (oracle: the controller stepped by hand)
    s, m = prior_trajectories(phase1, "braitenberg")
    avoider = _core.BraitenbergController()
    for t in (0, 50, 199):
        np.testing.assert_allclose(avoider.act(s[0, 0, t]), m[0, 0, t], rtol=0, atol=1e-3)
    rs, rm = prior_trajectories(phase1, "random")
    assert not np.array_equal(rm, m) and np.abs(rm).max() <= 1000
    with pytest.raises(ValueError, match="unknown prior 'k'"):
        prior_trajectories(phase1, "k")


def test_evite_reads_the_prior_its_config_names(phase1):
    from evite.phase2.discretise import ensure_discretisation
    from evite.phase2.explore import method_controller, run_controller

    _, disc = ensure_discretisation(phase1, SMALL.with_values({"clusters.restarts": 1}))
    runs = {}
    for prior in ("curiosity", "braitenberg", "random"):
        config = SMALL.with_values({"phase2.prior": prior, "phase2.lam": 20, "phase2.mu": 5})
        p = config.phase2

        def evite():
            return method_controller(config, "evite", arena=arenas.load("easy"), phase1=phase1, run=0, run_seed=3,
                                     disc=disc)

        c = evite()
        runs[prior] = run_controller(arenas.load("easy"), c, epochs=2, steps=200, seed=3)["p1"].tolist()
        # its tables are those of an empty controller filled with the prior's trajectories by hand
        from evite.phase2.explore import fill_from_archive, make_controller

        by_hand = make_controller(disc, p, run_seed=3)
        fill_from_archive(by_hand, *prior_trajectories(phase1, prior))
        fresh = evite()
        assert fresh.to_table_bytes() == by_hand.to_table_bytes()
    assert len({tuple(v) for v in runs.values()}) == 3
