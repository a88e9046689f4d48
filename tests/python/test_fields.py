"""Each C++ parameter struct is described once: its field table (_core.FIELDS) is the list of the defaults, of the
keyword arguments every binding that takes it accepts, of the dict it gives back, of the table file's header (the
controller's) and of the configuration tree's fields, and the C++ check refuses what the table's range refuses."""

import numpy as np
import pytest

import table_oracle as oracle
from evite import _core, arenas, params
from evite.params import DISCRETISATION_FIELDS, Config

STRUCTS = ("world", "rollout", "score", "controller")


def _names(struct):
    return [d["name"] for d in _core.FIELDS[struct]]


def _controller(**given):
    sc = np.zeros((3, 8), np.float32)
    sc[:, 0] = [0, 1000, 2000]
    mc = np.array([[-500, 500], [500, -500]], np.float32)
    return _core.Controller(sc, mc, mc - 100, mc + 100, **given)


@pytest.mark.parametrize("struct", STRUCTS)
def test_the_defaults_are_the_field_tables(struct):
    defaults = _core.defaults()[struct]
    assert list(defaults) == _names(struct)
    assert defaults == {d["name"]: d["default"] for d in _core.FIELDS[struct]}
    for d in _core.FIELDS[struct]:
        assert d["doc"] and d["range"] and d["kind"] in ("int", "float", "option")
        assert (d["choices"] is not None) == (d["kind"] == "option")
        assert _core.check_params(struct, {d["name"]: d["default"]}) is None, d["name"]


def test_the_controllers_defaults_keywords_params_and_header_list_the_same_fields():
    names = _names("controller")
    defaults = _core.defaults()["controller"]
    c = _controller(**defaults)  # every field, by name, as a keyword argument
    assert list(c.params) == names
    as_float32 = {k: float(np.float32(v)) if isinstance(v, float) else v for k, v in defaults.items()}
    assert c.params == {**as_float32, "babble_threshold": defaults["lam"]}  # 0 means lam; floats are float32
    assert [name for _, _, name in sorted(oracle.PARAMS)] == sorted(names, key=lambda n: next(
        d["header"] for d in _core.FIELDS["controller"] if d["name"] == n))
    assert all(n in _core.Controller.__init__.__doc__ for n in names)
    with pytest.raises(TypeError, match="unknown keyword argument 'lambda'; accepted: " + ", ".join(names)):
        _controller(**{"lambda": 4})
    # and a file's header carries each of them back (those not named here at their defaults)
    given = {**as_float32, "lam": 7, "mu": 5, "alpha": 0.25, "curious_probability": 0.5, "babble_threshold": 3,
             "sample_tries": 9, "eps_sensor": 321.0, "eps_motor": 123.0, "sensor_space": "log", "ir_table": "webots6",
             "babble_test": "sum_below", "motor_vector": "hold"}
    back = _core.Controller.from_table_bytes(_controller(**given).to_table_bytes()).params
    assert back == given
    assert oracle.decode(_controller(**given).to_table_bytes()).params == given


def test_the_world_rollout_and_score_bindings_take_every_field_of_their_tables():
    arena = arenas.load("easy")
    world = _core.defaults()["world"]
    _core.World(arena, seed=0, **world)
    _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=2, seed=0, **world)
    rollout = {**_core.defaults()["rollout"], "steps": 2}
    r = _core.rollout_genomes(arena, np.zeros((1, _core.GENOME_SIZE), np.float32), np.zeros(1, np.uint64),
                              **rollout, **world)
    sc, mc = _core.EpsilonClusters(8, 450.0), _core.EpsilonClusters(2, 150.0)
    _core.score_trajectories(r["sensors"], r["motors"], sc, mc, **_core.defaults()["score"])
    for call in (lambda: _core.World(arena, seed=0, ir_tabel="webots6"),
                 lambda: _core.rollout_genomes(arena, np.zeros((1, _core.GENOME_SIZE), np.float32),
                                               np.zeros(1, np.uint64), epoch=1)):
        with pytest.raises(TypeError, match="unknown keyword argument"):
            call()


def test_the_trees_cpp_fields_are_the_tables_lines():
    c = Config()
    phase2 = [name for name, spec, _ in params.walk() if name.startswith("phase2.") and spec.source]
    assert [f.split(".")[1] for f in phase2] + list(DISCRETISATION_FIELDS) == [
        n for n in _names("controller") if n not in DISCRETISATION_FIELDS] + list(DISCRETISATION_FIELDS)
    assert [f.split(".")[1] for f in params.field_names() if f.startswith("sim.")] == ["steps", *_names("world")]
    for struct in STRUCTS:
        values = params.cpp_values(c, struct)
        # each at the default of the C++ field the tree's field is (a sensor-model field: of the struct the tree names)
        owner = {spec.cpp_field()[1]: spec.cpp_field()[0] for _, spec, _ in params.walk() if spec.source
                 and (spec.cpp_field()[0] == struct or spec.cpp_field()[1] in _core.SENSOR_MODEL)}
        assert values == {k: _core.defaults()[owner[k]][k] for k in values}, struct
    # the tree gives every field of the controller, its sensor space and IR table those of the scoring and the world
    # (clusters.sensor_space, sim.ir_table), which the scoring holds too
    assert sorted(params.cpp_values(c, "controller")) == sorted(_names("controller"))
    assert {k: params.cpp_values(c, s)[k] for s in ("score", "controller") for k in _core.SENSOR_MODEL} == {
        "sensor_space": c.clusters.sensor_space, "ir_table": c.sim.ir_table}
    for name, spec, _ in params.walk():
        if spec.source:
            struct, field = spec.cpp_field()
            d = next(d for d in _core.FIELDS[struct] if d["name"] == field)
            assert spec.range_text() == d["range"] and spec.unit == d["unit"], name


def test_the_sensor_model_is_declared_once_for_every_struct_that_holds_it():
    # evite/robot/sensor_model.hpp: the world holds the IR table, phase 1's scoring and the controller both fields
    assert _core.SENSOR_MODEL == ("sensor_space", "ir_table")
    holders = {struct: {d["name"]: d for d in _core.FIELDS[struct]} for struct in STRUCTS}
    assert [s for s in STRUCTS if "ir_table" in holders[s]] == ["world", "score", "controller"]
    assert [s for s in STRUCTS if "sensor_space" in holders[s]] == ["score", "controller"]
    for name in _core.SENSOR_MODEL:
        found = [holders[s][name] for s in STRUCTS if name in holders[s]]
        described = [{k: v for k, v in d.items() if k not in ("default", "header")} for d in found]
        assert all(d == described[0] for d in described), name
    # one default for the IR table; the sensor space's is the struct's (the controller's raw is a table file's code 0)
    assert {holders[s]["ir_table"]["default"] for s in ("world", "score", "controller")} == {"webots2022"}
    assert (holders["score"]["sensor_space"]["default"], holders["controller"]["sensor_space"]["default"]) == (
        "distance", "raw")
    # what the tree holds outside phase2: the epsilons of clusters, and the sensor model where sim and clusters hold it
    assert DISCRETISATION_FIELDS == ("eps_sensor", "eps_motor", *_core.SENSOR_MODEL)


@pytest.mark.parametrize("struct,field,value,problem", [
    ("controller", "alpha", 1.5, "must be >= 0 and <= 1"),
    ("controller", "eps_motor", 0.0, "must be > 0"),
    ("controller", "lam", 501, "must be <= 500 (this build's capacity)"),
    ("controller", "motor_vector", "keep", "must be one of redraw, hold"),
    ("world", "wall_friction", -0.5, "must be >= 0"),
    ("rollout", "epochs", 0, "must be >= 1"),
    ("score", "entropy", "joint", "must be one of pairs, sensor, sum"),
])
def test_the_cpp_check_names_the_field_it_refuses_and_the_tree_says_it(struct, field, value, problem):
    assert _core.check_params(struct, {field: value}) == (field, problem)
    tree = {n: s for n, s, _ in params.walk() if s.source == f"cpp:{struct}.{field}"}
    for name in tree:
        with pytest.raises(ValueError, match=f"config field '{name}' " + problem.replace("(", r"\(").replace(")", r"\)")):
            Config().with_values({name: value})
