"""The configuration tree: one declaration per field, TOML that reruns a run, flags that mean one thing."""

import argparse
import ast
import dataclasses
from pathlib import Path

import pytest

import evite
from evite import _core, params
from evite.cli import build_parser, main
from evite.params import Config

PACKAGE = Path(evite.__file__).parent


def test_every_field_has_a_meaning_and_a_flag_of_its_own():
    names = params.field_names()
    assert len(names) >= 25
    flags = [params.flag(n) for n in names]
    assert len(set(flags)) == len(flags), "two fields share a flag"
    for name, spec, _ in params.walk():
        assert spec.doc, name


def test_defaults_the_cpp_core_has_come_from_it():
    cpp = _core.defaults()
    sourced = [(n, s.source, v) for n, s, v in params.walk() if s.source]
    assert len(sourced) >= 9
    for name, source, value in sourced:
        section, key = source[len("cpp:"):].split(".")
        assert value == cpp[section][key], name


def _literal(node):
    try:
        return ast.literal_eval(node)
    except (ValueError, TypeError, SyntaxError):
        return None


#: other names the package gives fields of the tree (the C++ controller's, the table file's)
SYNONYMS = {"epsilon_sensor": "eps_sensor", "epsilon_motor": "eps_motor", "lambda_": "lam", "n_restarts": "restarts"}


def _declared_again(source: str, where: str) -> list[str]:
    """The defaults in `source` that repeat a tree default: a keyword default, a dataclass field or an argparse
    default named like a field of the tree (or by one of its synonyms) and equal to its default, written as a
    literal or as a module constant holding one."""
    defaults = {n.rsplit(".", 1)[-1]: v for n, _, v in params.walk()}
    defaults.update({alias: defaults[name] for alias, name in SYNONYMS.items()})
    tree = ast.parse(source)
    constants = {t.id: _literal(n.value) for n in tree.body if isinstance(n, ast.Assign)
                 for t in n.targets if isinstance(t, ast.Name)}

    def value_of(node):
        return constants.get(node.id) if isinstance(node, ast.Name) else _literal(node)

    found = []
    for node in ast.walk(tree):
        pairs = []
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            a = node.args
            pos = a.posonlyargs + a.args
            pairs += list(zip([x.arg for x in pos[len(pos) - len(a.defaults):]], a.defaults))
            pairs += [(x.arg, d) for x, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None]
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None:
            pairs.append((node.target.id, node.value))
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "add_argument" and node.args:
            flag = _literal(node.args[0])
            for kw in node.keywords:
                if kw.arg == "default" and isinstance(flag, str):
                    pairs.append((flag.lstrip("-").replace("-", "_"), kw.value))
        for name, value in pairs:
            v = value_of(value)
            if name in defaults and v is not None and not isinstance(v, bool) and v == defaults[name]:
                found.append(f"{where}:{value.lineno} {name} = {v!r}")
    return found


def test_no_default_of_the_tree_is_declared_again_in_the_package():
    assert (PACKAGE / "params" / "tree.py").is_file()  # the package the check leaves out
    found = [f for path in sorted(PACKAGE.rglob("*.py")) if path.parent.name != "params"
             for f in _declared_again(path.read_text(), str(path.relative_to(PACKAGE)))]
    assert not found, "defaults declared outside evite.params: " + "; ".join(found)


def test_the_declared_twice_check_finds_literals_constants_synonyms_and_flags():
    c = Config()
    planted = (f"EPS = {c.clusters.eps_sensor!r}\n"
               f"def f(lam={c.phase2.lam}, *, epsilon_sensor=EPS, other=EPS): pass\n"
               f"def g(alpha=0.123): pass\n"
               f"p.add_argument('--restarts', type=int, default={c.clusters.restarts})\n")
    found = _declared_again(planted, "x.py")
    assert [f.split(" ")[1] for f in found] == ["lam", "epsilon_sensor", "restarts"]


def test_toml_round_trip_keeps_every_field():
    c = params.preset("quick").with_values({"phase2.alpha": 0.25, "experiment.arenas": ("maze",), "seed": 7})
    text = params.to_toml(c, title="t", facts={"n_s": 12})
    assert params.from_toml_text(text) == c
    assert text.splitlines()[0].startswith(f"# {params.TOML_FORMAT}")


@pytest.mark.parametrize("text, message", [
    ("[phase2]\nalpa = 0.3\n", "unknown key 'alpa' in \\[phase2\\]"),
    ("[phase3]\nalpha = 0.3\n", "unknown key or table 'phase3'"),
    ("[phase2]\nalpha = 2.0\n", "'phase2.alpha' must be >= 0 and <= 1, got 2.0"),
    ("[phase2]\nlam = 'big'\n", "'phase2.lam' must be an integer"),
    ("[experiment]\nmethods = ['im', 'foo']\n", "'experiment.methods': unknown method 'foo'"),
    ("[experiment]\nepochs = 10\nsnapshot_epoch = 20\n", "'experiment.snapshot_epoch' must be <= experiment.epochs"),
    ("seed = [\n", "not valid TOML"),
])
def test_a_bad_toml_file_is_refused_naming_the_file_and_the_field(tmp_path, text, message):
    f = tmp_path / "config.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=message) as e:
        params.read_toml(f)
    assert str(f) in str(e.value)


def test_dotted_names_reach_every_field_and_refuse_unknown_ones():
    c = Config()
    for name in params.field_names():
        assert c.with_values({name: c.get(name)}) == c
    with pytest.raises(ValueError, match="unknown config field 'phase2.alfa'"):
        c.with_values({"phase2.alfa": 1.0})
    assert c.with_values({"phase2.alpha": 1}).phase2.alpha == 1.0  # an integer is a number


def _subparsers(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices
    return {}


def test_a_flag_sets_the_same_field_in_every_subcommand_and_says_its_default():
    flags = {params.flag(n): n for n in params.field_names()}
    seen = {}
    for command, sub in _subparsers(build_parser()).items():
        for action in sub._actions:
            for opt in action.option_strings:
                if opt.startswith("--no-") and opt[5:] and f"--{opt[5:]}" in flags:
                    opt = f"--{opt[5:]}"
                if opt in flags:
                    assert action.dest == "field:" + flags[opt], f"{command} {opt} -> {action.dest}"
                    assert "(default: " in action.help, f"{command} {opt}"
                    seen.setdefault(opt, set()).add(command)
                elif action.dest.startswith("field:"):
                    pytest.fail(f"{command} {opt} sets {action.dest} but is not its flag")
    assert {"evolve", "reproduce", "sweep"} <= seen["--seed"]
    assert "--lam" in seen and "--offspring" in seen


def test_bad_flag_values_are_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "x"
    assert main(["reproduce", "--alpha", "2", "--out", str(out), "--executor", "local"]) == 2
    assert "'phase2.alpha' must be >= 0 and <= 1" in capsys.readouterr().err
    assert not out.exists()
    assert main(["sweep", "--param", "phase2.alfa", "--values", "0,1", "--out", str(out)]) == 2
    assert "unknown config field 'phase2.alfa'" in capsys.readouterr().err
    assert main(["reproduce", "--methods", "im,foo", "--out", str(out)]) == 2
    assert "'experiment.methods': unknown method 'foo'" in capsys.readouterr().err
    assert not out.exists()


TINY = {"experiment.arenas": ("easy",), "experiment.methods": ("curiosity", "evite"), "experiment.runs": 1,
        "experiment.epochs": 2, "sim.steps": 120, "phase1.generations": 2, "phase1.offspring": 4,
        "phase1.parents": 2, "phase1.archive_epochs": 1, "clusters.restarts": 1, "clusters.eps_motor": 300.0,
        "phase2.lam": 30, "phase2.mu": 8,
        "seed": 5}


@pytest.mark.slow
def test_a_reproduction_repeats_from_its_config_toml_alone(tmp_path):
    first = tmp_path / "first"
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(params.to_toml(Config().with_values(TINY)))
    common = ["--executor", "local", "--no-progress"]
    assert main(["reproduce", "--config", str(cfg), "--out", str(first), *common]) == 0
    again = tmp_path / "again"
    assert main(["reproduce", "--config", str(first / "config.toml"), "--out", str(again), *common]) == 0
    assert (again / "table1.csv").read_bytes() == (first / "table1.csv").read_bytes()
    assert (again / "config.toml").read_bytes() == (first / "config.toml").read_bytes()
    # the command also replays the first run of each arena into its page (docs/replay.md)
    assert (first / "replay-easy.html").stat().st_size > 0
    # a flag overrides the file's field, and the rerun says so in its own config.toml
    other = tmp_path / "other"
    assert main(["reproduce", "--config", str(first), "--seed", "6", "--out", str(other), *common]) == 0
    assert params.read_toml(other).diff(params.read_toml(first)) == ["seed"]


def test_a_phase1_run_repeats_from_its_config_toml_alone(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    flags = ["--generations", "2", "--offspring", "4", "--parents", "2", "--steps", "100", "--archive-epochs", "1",
             "--seed", "3", "--executor", "local", "--no-progress"]
    assert main(["evolve", *flags, "--out", str(a)]) == 0
    assert main(["evolve", "--config", str(a / "config.toml"), "--executor", "local", "--no-progress",
                 "--out", str(b)]) == 0
    for name in ("log.csv", "best.npz", "archive.npz", "config.toml"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_sections_are_frozen_and_checked_when_made():
    with pytest.raises(dataclasses.FrozenInstanceError):
        Config().phase2.alpha = 0.1
    with pytest.raises(ValueError, match="'phase1.parents' must be <= phase1.offspring"):
        Config().with_values({"phase1.parents": 30})


@pytest.mark.slow
def test_importing_evite_imports_neither_gymnasium_nor_matplotlib():
    import subprocess
    import sys

    code = "import sys, evite, evite.params, evite.experiment.reproduce; print(sorted(m for m in ('gymnasium', 'matplotlib') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_a_named_reading_sets_every_open_choice_and_flags_override_it(capsys):
    # a reading is its changes to the defaults; applied to any tree, it sets every open choice
    away = Config().with_values({"phase2.alpha": 0.9, "clusters.eps_motor": 300.0, "seed": 4})
    for name, changes in params.READINGS.items():
        values = params.reading_values(name)
        assert set(values) == set(params.OPEN_CHOICES) and set(changes) <= set(values), name
        assert {k: values[k] for k in changes} == changes
        c = params.with_reading(away, name)
        assert all(c.get(k) == v for k, v in values.items()) and c.seed == 4
    assert main(["params", "--reading", "first", "--toml"]) == 0
    text = capsys.readouterr().out
    assert params.from_toml_text(text) == params.with_reading(Config(), "first")
    args = build_parser().parse_args(["evolve", "--reading", "first", "--sensor-space", "log", "--out", "x"])
    c = params.config_from_args(args, Config())
    assert c.clusters.sensor_space == "log" and c.phase1.entropy == params.reading_changes("first")["phase1.entropy"]


def test_a_reading_is_named_by_what_it_is_and_its_earlier_name_is_an_alias(capsys):
    assert params.ALIASES == {"first": "footprint-host", "second": "footprint-eps900", "third": "shared-raw",
                              "fourth": "distance-lineages"}
    for alias, name in params.ALIASES.items():
        assert params.reading_name(alias) == name and params.reading_values(alias) == params.reading_values(name)
        args = build_parser().parse_args(["params", "--reading", alias])
        assert args.reading == alias
    # the earlier names, by the order they were chosen in, each name a reading of its own changes
    assert len({tuple(sorted(params.READINGS[n].items())) for n in params.ALIASES.values()}) == 4
    with pytest.raises(ValueError, match="unknown reading 'fifth': choose distance-lineages, shared-raw.*first = "):
        params.reading_values("fifth")
    with pytest.raises(SystemExit):
        build_parser().parse_args(["params", "--reading", "fifth"])
    assert "invalid choice: 'fifth'" in capsys.readouterr().err


def test_the_stable_modules_name_what_the_core_binds():
    import evite.experiment
    import evite.sim

    for module in (evite.sim, evite.experiment):
        for name in module.__all__:
            assert getattr(module, name) is not None, f"{module.__name__}.{name}"
    assert evite.sim.World is _core.World and evite.experiment.Controller is _core.Controller


def test_no_abbreviation_stands_for_a_flag():
    parser = build_parser()
    with pytest.raises(SystemExit):
        parser.parse_args(["simulate", "--arena", "maze"])  # simulate's field is --arenas; --arena is phase 1's


def test_a_field_added_after_runs_were_recorded_leaves_their_identity_as_it_was_at_their_value():
    # the identity a run file's hash and phase 1's key are taken over: the tree as it was before the added fields,
    # wherever they stand at the value the runs recorded without them had, whatever their default is now
    import hashlib
    import json

    from evite.evolution.run import phase1_key
    from evite.experiment.layout import config_sha256

    added = [name for name, spec, _ in params.walk() if spec.added]
    assert added == ["phase1.lineages", "phase2.prior"]
    c = Config().with_values({"phase1.lineages": 1, "phase2.prior": "curiosity"})
    before = {k: v for k, v in c.to_dict().items() if k not in added}
    assert c.identity() == before
    assert config_sha256(c) == hashlib.sha256(json.dumps(before, sort_keys=True).encode()).hexdigest()
    assert "phase1.lineages" not in phase1_key(c)
    # set away from that value, default or not, it is part of the run
    assert Config().phase1.lineages != 1 and Config().identity()["phase1.lineages"] == Config().phase1.lineages
    five = c.with_values({"phase1.lineages": 5, "phase2.prior": "random"})
    assert five.identity()["phase1.lineages"] == 5 and five.identity()["phase2.prior"] == "random"
    assert config_sha256(five) != config_sha256(c) and phase1_key(five)["phase1.lineages"] == 5
