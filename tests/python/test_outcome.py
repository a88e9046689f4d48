"""What a phase 1 gave (evite.evolution.outcome): K's motor repertoire, the rank correlation and the re-rolled last
generation, each against an oracle of its own."""

import math

import numpy as np
import pytest

from evite.evolution import outcome as oc
from evite.executors import LocalExecutor
from evite.evolution.run import read_log, run_evolution
from evite.params import Config


def test_the_motor_repertoire_counts_full_speed_commands_turns_each_way_and_a_pinned_wheel():
    motors = np.array([[1000, 1000], [995, -200], [0, 0], [-300, 989]], float)
    # right faster by >= 100: left turns; |difference| < 100: straight; a wheel >= 940 with one sign everywhere
    centres = np.array([[950, 1000], [-940, 990], [300, 1000], [500, 560]], float)
    r = oc.motor_repertoire(motors, centres)
    assert r["full_speed"] == pytest.approx(2 / 4)  # 989 is not at full speed
    assert (r["left"], r["straight"], r["right"]) == (2, 2, 0)
    assert r["pinned"] == ""  # the right wheel: 560 < 940
    centres[3] = (500, -990)
    assert oc.motor_repertoire(motors, centres)["pinned"] == ""  # one sign in every cluster: no longer
    pinned = oc.motor_repertoire(motors, np.array([[-1000, 200], [-950, -400], [-980, 990]], float))
    assert pinned["pinned"] == "left -" and (pinned["left"], pinned["straight"], pinned["right"]) == (3, 0, 0)
    both = oc.motor_repertoire(motors, np.array([[990, 990], [-990, -990], [990, -990]], float))
    assert both["pinned"] == "" and (both["left"], both["right"]) == (0, 1)


def test_the_rank_correlation_is_spearmans_with_mean_ranks_for_ties():
    # ranks of a: 1, 2.5, 2.5, 4; of b: 4, 3, 2, 1 (by hand): rho = 1 - 6 sum d^2 / (n (n^2 - 1)) does not hold with
    # ties, so the oracle is Pearson's r of the ranks
    a, b = [1.0, 5.0, 5.0, 9.0], [40.0, 30.0, 20.0, 10.0]
    ra, rb = np.array([1, 2.5, 2.5, 4]), np.array([4, 3, 2, 1])
    want = np.corrcoef(ra, rb)[0, 1]
    assert oc.rank_correlation(a, b) == pytest.approx(want, abs=1e-12)
    assert oc.rank_correlation([1, 2, 3], [3, 4, 9]) == pytest.approx(1.0)
    assert math.isnan(oc.rank_correlation([1, 1, 1], [1, 2, 3]))


@pytest.mark.parametrize("clusters", ["run", "genome"])
def test_the_last_generation_rolls_out_again_with_its_seeds_and_coverage(tmp_path, clusters):
    cfg = Config().with_values({"seed": 4, "sim.steps": 300, "phase1.generations": 3, "phase1.parents": 2,
                                "phase1.offspring": 5, "phase1.archive_epochs": 2, "phase1.eval_epochs": 2,
                                "phase1.clusters": clusters, "phase1.lineages": 1})
    with LocalExecutor() as ex:
        run_evolution(cfg, tmp_path, executor=ex, progress=False)
    fitness, covered = oc.last_generation_coverage(cfg, tmp_path)
    assert fitness.shape == covered.shape == (5,) and (covered > 0).all()
    if clusters == "genome":
        # a genome's own clusters make its fitness a function of its trajectories alone: scored again, the
        # re-rolled trajectories give the fitness the run recorded, bit for bit (they are the same trajectories)
        from evite import _core, arenas
        from evite.evolution.fitness import SensorimotorFitness
        from evite.evolution.run import STREAM_EVALUATION, load_population, world_seeds

        genomes, _ = load_population(tmp_path / "best.npz")
        r = _core.rollout_genomes(arenas.load("easy"), genomes, world_seeds(4, STREAM_EVALUATION, 2, 5),
                                  epochs=2, steps=300)
        again = SensorimotorFitness(eps_sensor=cfg.clusters.eps_sensor, eps_motor=cfg.clusters.eps_motor,
                                    clusters="genome").score(r["sensors"], r["motors"])
        np.testing.assert_array_equal(again, fitness)
    o = oc.outcome(cfg, tmp_path)
    log = read_log(tmp_path / "log.csv")
    assert o["elite_since"] == log[-1]["elite_since"] and 0 <= o["elite_since"] <= 2
    assert o["genomes"] == 2 and o["distinct_genomes"] == 2
    assert o["left"] + o["straight"] + o["right"] >= 1
