"""A plug-in method's fields in the tree: method.NAME.KEY, its [method.NAME] table of config.toml, the flag that sets
them, and a tree of the built-in methods alone as it was before methods were plug-ins."""

import hashlib
import json

import pytest

from evite.cli import main
from evite.experiment.layout import config_sha256
from evite.params import Config, from_toml_text, to_toml

SPIN = "plugin_methods:spin"


def test_a_tree_of_the_built_in_methods_has_no_method_fields():
    c = Config()
    assert c.method_params == () and not any(k.startswith("method.") for k in c.to_dict())
    assert "[method" not in to_toml(c)
    # the hash a run file records is that of the same fields as before
    assert config_sha256(c) == hashlib.sha256(json.dumps(c.identity(), sort_keys=True).encode()).hexdigest()


def test_a_plug_ins_defaults_are_recorded_and_its_table_reruns_it():
    c = Config().with_values({"experiment.methods": ("im", SPIN)})
    assert c.method_params == ((SPIN, (("package", ""), ("version", ""), ("speed", 300.0))),)
    assert c.method_values(SPIN) == {"speed": 300.0} and c.get(f"method.{SPIN}.speed") == 300.0
    d = c.with_values({f"method.{SPIN}.speed": 120})
    assert d.method_values(SPIN) == {"speed": 120.0} and d != c and d.diff(c) == [f"method.{SPIN}.speed"]
    text = to_toml(d)
    assert f'[method."{SPIN}"]\n' in text and "speed = 120.0\n" in text
    assert from_toml_text(text) == d
    # dropped with the method, kept with it
    assert d.with_values({"experiment.methods": ("im",)}).method_params == ()
    assert d.with_values({"seed": 4}).method_values(SPIN) == {"speed": 120.0}


@pytest.mark.parametrize("text, says", [
    (f'[experiment]\nmethods = ["im"]\n\n[method."{SPIN}"]\nspeed = 1.0\n',
     f"config field 'method.{SPIN}.speed': {SPIN} is not one of experiment.methods (im)"),
    (f'[experiment]\nmethods = ["{SPIN}"]\n\n[method."{SPIN}"]\nspeeed = 1.0\n', "has no parameter 'speeed'"),
    (f'[experiment]\nmethods = ["{SPIN}"]\n\n[method]\nspeed = 1.0\n', "'method' must hold one table per method"),
    ('[experiment]\nmethods = ["im", "nowhere:f"]\n', "config field 'experiment.methods': method 'nowhere:f': cannot import"),
])
def test_a_bad_method_table_is_refused_naming_the_file_and_field(text, says):
    with pytest.raises(ValueError) as e:
        from_toml_text(text, source="cfg.toml")
    assert str(e.value).startswith("cfg.toml: ") and says in str(e.value)


def test_the_method_param_flag_sets_a_field_and_is_refused_for_a_method_not_run(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["reproduce", "--methods", "im", "--method-param", f"{SPIN}.speed=2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and f"'method.{SPIN}.speed': {SPIN} is not one of experiment.methods" in err
    assert main(["reproduce", "--methods", SPIN, "--method-param", f"{SPIN}.speed=fast", "--out", str(out)]) == 2
    assert "must be a finite number, got 'fast'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:  # argparse's usage and error
        main(["reproduce", "--methods", "im", "--method-param", "speed", "--out", str(out)])
    assert e.value.code == 2 and "expected NAME.KEY=VALUE" in capsys.readouterr().err
    assert not out.exists()


def test_evite_methods_lists_every_registered_method_and_a_named_ones_parameters(capsys):
    assert main(["methods", "--json"]) == 0
    listed = {d["name"]: d for d in json.loads(capsys.readouterr().out)}
    assert {"curiosity", "im", "evite", "evite_local", "braitenberg", "random"} <= set(listed)
    assert listed["random"]["reference"] and listed["evite_local"]["phase1_on_target"]
    assert main(["methods", SPIN]) == 0
    assert "spinner" in capsys.readouterr().out
    assert main(["methods", "nope"]) == 2
    assert "unknown method 'nope'" in capsys.readouterr().err
