"""Phase 1's fitnesses found by name: the entropy variants and novelty registered in evite.fitness, the tree's
[fitness] table, and a tree of the entropy fitness as it was before fitnesses were plug-ins."""

import importlib.metadata

import pytest

from evite.evolution import fitnesses
from evite.evolution.fitness import SensorimotorFitness
from evite.evolution.novelty import NoveltyFitness
from evite.params import Config, from_toml_text, to_toml


def test_each_entropy_variant_and_novelty_are_registered_fitnesses():
    names = {ep.name for ep in importlib.metadata.entry_points(group="evite.fitness") if ep.dist.name == "evite"}
    assert names == {"pairs", "sensor", "sum", "novelty"} and set(fitnesses.ENTROPIES) < names
    for variant in fitnesses.ENTROPIES:
        c = Config().with_values({"phase1.entropy": variant})
        assert c.fitness() == (variant, {}) and c.fitness_params == ()
        f = fitnesses.make(c)
        assert type(f) is SensorimotorFitness and f.options["entropy"] == variant
    assert fitnesses.resolve("novelty").params["k"] == 15


def test_the_entropy_fitness_is_the_trees_phase1_entropy_and_writes_no_table():
    c = Config()
    assert c.fitness() == (c.phase1.entropy, {}) and not any(k.startswith("fitness.") for k in c.to_dict())
    assert "[fitness]" not in to_toml(c)
    # an entropy variant named as the fitness is phase1.entropy's choice
    other = next(v for v in fitnesses.ENTROPIES if v != c.phase1.entropy)
    d = c.with_values({"fitness.name": other})
    assert d.phase1.entropy == other and d.fitness_params == () and d == c.with_values({"phase1.entropy": other})


def test_novelty_is_recorded_in_a_fitness_table_that_reruns_it():
    c = Config().with_values({"fitness.name": "novelty", "fitness.k": "7", "fitness.archive": "random"})
    name, params = c.fitness()
    assert name == "novelty" and params["k"] == 7 and params["archive"] == "random" and params["rho_min"] == 0.1
    text = to_toml(c)
    assert '[fitness]\n' in text and 'name = "novelty"\n' in text and "k = 7\n" in text
    assert from_toml_text(text) == c
    f = fitnesses.make(c)
    assert type(f) is NoveltyFitness and f.options["k"] == 7 and f.options["seed"] == c.seed
    # back to an entropy variant: none of novelty's fields stay
    assert c.with_values({"fitness.name": "pairs"}).fitness_params == ()


@pytest.mark.parametrize("values, says", [
    ({"fitness.name": "curiosity"}, "config field 'fitness.name': unknown fitness 'curiosity': registered fitnesses are "),
    ({"fitness.name": "novelty", "fitness.kk": 2}, "config field 'fitness.kk': novelty has no parameter 'kk'"),
    ({"fitness.name": "novelty", "fitness.k": "many"}, "config field 'fitness.k' must be an integer, got 'many'"),
    ({"fitness.k": 3}, "config field 'fitness.k': the entropy fitness takes its fields from phase1 and clusters"),
])
def test_a_bad_fitness_is_refused_naming_the_field(values, says):
    with pytest.raises(ValueError) as e:
        Config().with_values(values)
    assert says in str(e.value)
