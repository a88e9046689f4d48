"""The default reading tied to its record: the tree every command starts from is the one of the recorded run that
docs/results.md reports, and the reading is the one docs/fidelity.md chose, value for value.

A new default reading changes ``DEFAULT_READING``, ``READINGS``, ``DEFAULT_RECORD``, the block that ends
docs/fidelity.md and the recorded run together; any one of them alone fails here.
"""

import re
import tomllib
from pathlib import Path

from evite import params
from evite.cli import build_parser
from evite.experiment.cli import reproduce_config

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _tree_of(argv):
    """The tree ``evite reproduce`` runs with these arguments."""
    return reproduce_config(build_parser().parse_args(["reproduce", *argv, "--out", "unused"]))


def _differences(record: params.Config, tree: params.Config) -> list[str]:
    return [f"{name}: recorded {record.get(name)!r}, default {tree.get(name)!r}"
            for name in params.field_names() if record.get(name) != tree.get(name)]


def test_the_full_preset_runs_the_recorded_run_field_for_field():
    # a field the record does not name reads at its default, as `evite reproduce --config` on the record reruns it
    record = params.read_toml(DOCS / "results" / params.DEFAULT_RECORD)
    assert _differences(record, _tree_of(["--preset", "full"])) == []
    assert _differences(record, params.default_config(params.preset("full"))) == []


def test_docs_results_md_reports_the_record():
    assert f"(results/{params.DEFAULT_RECORD})" in (DOCS / "results.md").read_text()


def fidelity_block() -> dict:
    """The TOML block under docs/fidelity.md's last heading, "The chosen reading, for the tests"."""
    text = (DOCS / "fidelity.md").read_text()
    heading = "# The chosen reading, for the tests"
    assert heading in text, f"docs/fidelity.md has no heading '{heading}'"
    section = text.split(heading, 1)[1]
    assert not re.search(r"^#", section, flags=re.M), "the chosen reading's heading must be docs/fidelity.md's last"
    (block,) = re.findall(r"^```toml\n(.*?)^```$", section, flags=re.M | re.S)
    return tomllib.loads(block)


def test_the_default_reading_is_the_one_docs_fidelity_md_chose_value_for_value():
    block = fidelity_block()
    assert block["reading"] == params.DEFAULT_READING
    assert block["record"] == params.DEFAULT_RECORD
    values = block["values"]
    assert sorted(values) == sorted(params.OPEN_CHOICES)
    chosen = params.READINGS[params.DEFAULT_READING]
    assert {k: chosen[k] for k in values} == {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}
    # and the tree every command starts from holds them, as does the record
    tree = _tree_of(["--preset", "quick"])
    record = params.read_toml(DOCS / "results" / params.DEFAULT_RECORD)
    assert {k: tree.get(k) for k in values} == {k: record.get(k) for k in values} == chosen


def test_the_first_reading_is_its_recorded_runs_open_choices():
    # the first full run was recorded before the two references existed: its methods are the paper's three and the
    # control; every open choice is the first reading's
    record = params.read_toml(DOCS / "results" / "first-full-config.toml")
    tree = _tree_of(["--preset", "full", "--reading", "first"])
    assert {k: record.get(k) for k in params.OPEN_CHOICES} == params.READINGS["first"]
    assert _differences(record, tree) == [
        f"experiment.methods: recorded {record.experiment.methods!r}, default {tree.experiment.methods!r}"]


def test_the_second_reading_is_its_recorded_runs_open_choices():
    # the full run docs/results.md reports beside the default's, under the reading the first round chose
    record = params.read_toml(DOCS / "results" / "second-full-config.toml")
    assert {k: record.get(k) for k in params.OPEN_CHOICES} == params.READINGS["second"]


def test_the_quick_preset_runs_the_recorded_make_run():
    # the README's Table 1 is docs/results/quick-table1.md, make run's table1.md recorded beside its config (make
    # record-quick records both): a new default reading records them again
    record = params.read_toml(DOCS / "results" / "quick-config.toml")
    assert _differences(record, _tree_of(["--preset", "quick"])) == []


def test_the_screen_preset_runs_the_recorded_screens_base_under_the_first_reading():
    record = params.read_toml(DOCS / "results" / "screen-config.toml")
    assert _differences(record, _tree_of(["--preset", "screen", "--reading", "first"])) == []
