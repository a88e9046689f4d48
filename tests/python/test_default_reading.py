"""The defaults are the chosen reading, tied to its record: the tree every command starts from (``Config()``,
``evite params``, a partial ``--config``, every command's flags, the ``evite-controller`` binary) is the one of
the recorded run that docs/results.md reports, and the open choices' values are the ones
docs/results/chosen-reading.toml states.

A new default changes the field tables' defaults, docs/results/chosen-reading.toml and the recorded run together;
any one of them alone fails here.
"""

import subprocess
import sys
import tomllib
from pathlib import Path

from evite import params
from evite.cli import build_parser
from evite.experiment.cli import reproduce_config

DOCS = Path(__file__).resolve().parents[2] / "docs"
CHOSEN = DOCS / "results" / "chosen-reading.toml"


def _tree_of(argv):
    """The tree ``evite reproduce`` runs with these arguments."""
    return reproduce_config(build_parser().parse_args(["reproduce", *argv, "--out", "unused"]))


def _differences(record: params.Config, tree: params.Config) -> list[str]:
    return [f"{name}: recorded {record.get(name)!r}, default {tree.get(name)!r}"
            for name in params.field_names() if record.get(name) != tree.get(name)]


def _chosen() -> dict:
    return tomllib.loads(CHOSEN.read_text())


def test_the_full_preset_runs_the_recorded_run_field_for_field():
    # a field the record does not name reads at its default, as `evite reproduce --config` on the record reruns it
    record = params.read_toml(DOCS / "results" / _chosen()["record"])
    assert _differences(record, _tree_of(["--preset", "full"])) == []
    assert _differences(record, params.preset("full")) == []
    assert _chosen()["record"] == params.DEFAULT_RECORD


def test_docs_results_md_reports_the_record():
    assert f"(results/{params.DEFAULT_RECORD})" in (DOCS / "results.md").read_text()


def test_the_defaults_are_the_chosen_reading_value_for_value():
    chosen = _chosen()
    assert sorted(chosen) == ["reading", "record"]
    # the chosen reading changes nothing of the defaults, which hold the record's value of every open choice
    assert params.reading_changes(chosen["reading"]) == {}
    record = params.read_toml(DOCS / "results" / chosen["record"])
    values = {k: record.get(k) for k in params.OPEN_CHOICES}
    assert params.reading_values(chosen["reading"]) == values == {k: params.Config().get(k) for k in values}
    # every other reading changes some open choice, and nothing else
    for name, changes in params.READINGS.items():
        assert set(changes) <= set(params.OPEN_CHOICES), name
        assert (changes == {}) == (name == chosen["reading"]), name


def test_config_evite_params_a_partial_config_and_every_command_start_from_the_same_tree(tmp_path):
    tree = params.Config()
    # evite params, as TOML, reads back as the defaults
    r = subprocess.run([sys.executable, "-m", "evite", "params", "--toml"], capture_output=True, text=True, check=True,
                       timeout=120)
    assert params.from_toml_text(r.stdout) == tree
    # a partial --config of the user's own: every field it does not name is at its default, the open choices too
    partial = tmp_path / "partial.toml"
    partial.write_text("seed = 3\n\n[sim]\nsteps = 200\n")
    wanted = tree.with_values({"seed": 3, "sim.steps": 200})
    assert _differences(wanted, params.read_toml(partial)) == []
    assert _differences(wanted, _tree_of(["--config", str(partial)])) == []
    # a config.toml evite wrote before a field existed ran that field's value of those days, not today's default
    old = tmp_path / "old.toml"
    old.write_text("# evite-config-1: reproduction\nseed = 3\n\n[sim]\nsteps = 200\n")
    assert _differences(wanted.with_values({"sim.time_step": 0.032, "phase1.entropy": "pairs",
                                            "clusters.target": "host", "experiment.measure": "footprint",
                                            "phase1.clusters": "run", "phase1.lineages": 1,
                                            "clusters.sensor_space": "raw", "experiment.phase1_runs": "shared"}),
                        params.read_toml(old)) == []
    # every command runs the defaults' open choices, and its help says so
    assert _tree_of([]) == params.preset("quick")
    for command in ("reproduce", "evolve", "simulate", "explore", "sweep", "screen"):
        r = subprocess.run([sys.executable, "-m", "evite", command, "--help"], capture_output=True, text=True,
                           check=True, timeout=120)
        helps = " ".join(r.stdout.split())
        for name in ("sim.time_step", "phase1.entropy", "experiment.measure", "clusters.target"):
            if params.flag(name) + " " in helps:
                assert f"(default: {tree.get(name)})" in helps.split(params.flag(name) + " ", 1)[1], (command, name)


def test_the_binary_runs_the_trees_world_defaults(controller_binary):
    # evite-controller's world options not given on its command line are the tree's sim fields
    r = subprocess.run([controller_binary, "defaults"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    printed = dict(line.split(" = ", 1) for line in r.stdout.splitlines())
    world = params.cpp_values(params.Config().sim, "world")
    assert sorted(printed) == sorted(world)
    for name, value in world.items():
        assert (printed[name].strip("'") if isinstance(value, str) else float(printed[name])) == value, name


def test_the_first_reading_is_its_recorded_runs_open_choices():
    # the first full run was recorded before the two references existed: its methods are the paper's three and the
    # control; every open choice is the first reading's
    record = params.read_toml(DOCS / "results" / "first-full-config.toml")
    tree = _tree_of(["--preset", "full", "--reading", "first"])
    assert {k: record.get(k) for k in params.OPEN_CHOICES} == params.reading_values("first")
    assert _differences(record, tree) == [
        f"experiment.methods: recorded {record.experiment.methods!r}, default {tree.experiment.methods!r}"]


def test_the_second_reading_is_its_recorded_runs_open_choices():
    # the full run docs/results.md reports beside the default's, under the reading the first round chose
    record = params.read_toml(DOCS / "results" / "second-full-config.toml")
    assert {k: record.get(k) for k in params.OPEN_CHOICES} == params.reading_values("second")


def test_the_third_reading_is_its_recorded_runs_open_choices():
    # the full run docs/results.md reports under the reading the second round chose, the defaults before the third
    record = params.read_toml(DOCS / "results" / "third-full-config.toml")
    assert {k: record.get(k) for k in params.OPEN_CHOICES} == params.reading_values("third")


def test_the_quick_preset_runs_the_recorded_make_run():
    # the README's Table 1 is docs/results/quick-table1.md, make run's table1.md recorded beside its config (make
    # record-quick records both): a new default reading records them again
    record = params.read_toml(DOCS / "results" / "quick-config.toml")
    assert _differences(record, _tree_of(["--preset", "quick"])) == []


def test_the_screen_preset_runs_the_recorded_screens_base_under_the_first_reading():
    record = params.read_toml(DOCS / "results" / "screen-config.toml")
    assert _differences(record, _tree_of(["--preset", "screen", "--reading", "first"])) == []
