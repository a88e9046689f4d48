"""Finding a method by name: the registered entry points, ``package.module:Factory``, a factory's parameters and
traits, and the refusals, each naming the method."""

import importlib.metadata

import pytest

from evite import methods
from evite.methods import builtin


def test_the_experiments_six_methods_are_registered_entry_points_of_the_package():
    eps = {ep.name: ep for ep in importlib.metadata.entry_points(group="evite.methods") if ep.dist.name == "evite"}
    assert sorted(eps) == ["braitenberg", "curiosity", "evite", "evite_local", "im", "random"]
    for name, ep in eps.items():
        m = methods.resolve(name)
        assert m.factory is getattr(builtin, name) and m.target == ep.value == f"evite.methods.builtin:{name}"
        assert m.package == "evite" and m.params == {} and not m.recorded and m.record({}) == {}
    labels = {n: methods.resolve(n).label for n in eps}
    assert labels == {"curiosity": "Curiosity", "im": "IM", "evite": "EvITE", "evite_local": "EvITE, phase 1 on this arena",
                      "braitenberg": "Braitenberg", "random": "random actions"}
    assert {n for n in eps if methods.resolve(n).traits.reference} == {"braitenberg", "random"}
    assert {n for n in eps if methods.resolve(n).traits.phase1_on_target} == {"evite_local"}


def test_a_module_factory_is_found_with_its_parameters_and_traits():
    m = methods.resolve("plugin_methods:spin")
    assert m.params == {"speed": 300.0} and m.label == "spinner" and m.target == "plugin_methods:spin"
    assert m.package == "" and m.recorded  # a module of no package: recorded, so that its parameters are
    assert m.record({}) == {"package": "", "version": "", "speed": 300.0}
    assert m.record({"speed": "250"})["speed"] == 250.0  # text from the command line, read as the default's kind
    c = methods.resolve("plugin_methods:Spinner")  # a class is a factory too: its __init__'s parameters
    assert list(c.params) == ["speed", "bad_from", "bad"] and c.params["speed"] == 300.0 and c.params["bad_from"] == -1
    assert methods.resolve("plugin_methods:nan_wheels").label == "plugin_methods:nan_wheels"  # no traits: its name


@pytest.mark.parametrize("name, says", [
    ("nope", "unknown method 'nope': registered methods are braitenberg, curiosity, evite, evite_local, im, random"),
    ("no_such_module:f", "method 'no_such_module:f': cannot import no_such_module: ModuleNotFoundError"),
    ("plugin_methods:absent", "method 'plugin_methods:absent': plugin_methods has no absent"),
    ("plugin_methods:two_positional", "must take one positional argument, the run's context"),
    ("plugin_methods:no_default", "parameter 'speed' must be keyword-only with a default"),
    ("plugin_methods:bad_default", "parameter 'speeds' must be keyword-only with a default that is a bool, an int"),
    ("../evil", "a method's name is letters, digits and _ . : -"),
])
def test_a_method_that_cannot_be_found_or_read_is_refused_naming_it(name, says):
    with pytest.raises(ValueError, match=None) as e:
        methods.resolve(name)
    assert says in str(e.value) and len(str(e.value).splitlines()) == 1


@pytest.mark.parametrize("given, says", [
    ({"sped": 1.0}, "config field 'method.plugin_methods:spin.sped': plugin_methods:spin has no parameter 'sped' "
                    "(its parameters: speed)"),
    ({"speed": "fast"}, "config field 'method.plugin_methods:spin.speed' must be a finite number, got 'fast'"),
    ({"speed": True}, "must be a finite number, got True"),
    ({"version": "2.0"}, "the run was made with the module version '2.0', but '' is installed here"),
])
def test_a_parameter_the_method_does_not_take_is_refused_naming_the_field(given, says):
    with pytest.raises(ValueError) as e:
        methods.resolve("plugin_methods:spin").record(given)
    assert says in str(e.value)
