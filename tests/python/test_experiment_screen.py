"""The screen: a reading per change, phase 1 shared only where it reads the same fields, figures per reading."""

import csv
import json
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

from evite import params
from evite.cli import main
from evite.experiment.screen import one_at_a_time, parse_change, plan, reading_name, same_trees

TINY = ["--reading", "first", "--runs", "2", "--epochs", "4", "--generations", "2", "--archive-epochs", "1", "--restarts", "1", "--steps", "150",
        "--eps-motor", "300", "--executor", "local", "--no-progress"]


def test_readings_are_named_by_their_changes_and_checked_before_any_work():
    assert one_at_a_time(["phase2.alpha=0,1"]) == [{"phase2.alpha": 0.0}, {"phase2.alpha": 1.0}]
    assert parse_change("phase2.lam=50;phase2.mu=10") == {"phase2.lam": 50, "phase2.mu": 10}
    assert reading_name({"phase2.lam": 50, "phase2.mu": 10}) == "phase2.lam=50+phase2.mu=10"
    names = [n for n, _ in plan(params.preset("screen"), [{"phase2.alpha": 0.25}, {"phase2.alpha": 0.2}])]
    assert names == ["base", "phase2.alpha=0.25", "phase2.alpha=0.2"]
    # the same tree runs once, whatever its name: the base's own value, or one tree reached two ways
    base = params.preset("screen")
    same = [{"phase2.alpha": base.phase2.alpha}, {"phase2.lam": 50, "phase2.mu": 10}, {"phase2.mu": 10, "phase2.lam": 50},
            {"phase2.alpha": 0.2}, {"phase2.alpha": 0.2}]
    assert [n for n, _ in plan(base, same)] == ["base", "phase2.lam=50+phase2.mu=10", "phase2.alpha=0.2"]
    assert same_trees(base, same) == {f"phase2.alpha={base.phase2.alpha}": "base",
                                      "phase2.mu=10+phase2.lam=50": "phase2.lam=50+phase2.mu=10"}
    with pytest.raises(ValueError, match="'phase2.alpha' must be >= 0 and <= 1"):
        plan(params.preset("screen"), [{"phase2.alpha": 3.0}])


def test_a_screen_writes_one_row_per_reading_and_shares_phase1_only_when_it_may(tmp_path, capsys):
    out = tmp_path / "s"
    args = ["screen", "--out", str(out), *TINY, "--vary", "phase2.alpha=0", "--vary", "clusters.eps_sensor=900"]
    assert main(args) == 0
    rows = list(csv.DictReader((out / "screen.csv").open()))
    assert [r["reading"] for r in rows] == ["base", "phase2.alpha=0.0", "clusters.eps_sensor=900.0"]
    # alpha is read by phase 2 alone: its reading shares the base's phase 1; the sensor epsilon is not
    assert len(list((out / "phase1").iterdir())) == 2
    assert rows[0]["curiosity_p1_median"] == rows[1]["curiosity_p1_median"]
    for r in rows:
        assert float(r["im_babbling"]) <= 1.0 and int(r["n_s"]) >= 1
    for entry in json.loads((out / "readings.json").read_text()):
        assert params.read_toml(out / entry["folder"] / "config.toml").experiment.runs == 2
    assert (out / "screen.png").stat().st_size > 0 and "| `base` |" in (out / "screen.md").read_text()
    # a rerun resumes: nothing is computed again, the table is the same
    before = (out / "screen.csv").read_bytes()
    assert main(args) == 0
    assert (out / "screen.csv").read_bytes() == before


def test_a_reading_the_controller_cannot_hold_is_reported_and_the_screen_goes_on(tmp_path):
    out = tmp_path / "s"
    # a sensor epsilon of 1 raw unit on 3,000 archive vectors: more sensor clusters than the host controller holds
    assert main(["screen", "--out", str(out), *TINY, "--change", "clusters.eps_sensor=1;phase1.archive_epochs=10",
                 "--vary", "phase2.alpha=0"]) == 0
    rows = {r["reading"]: r for r in csv.DictReader((out / "screen.csv").open())}
    bad = rows["clusters.eps_sensor=1.0+phase1.archive_epochs=10"]
    assert "exceed the host controller's capacity" in bad["error"] and bad["fits_robot"] == "no"
    assert rows["phase2.alpha=0.0"]["error"] == "" and float(rows["phase2.alpha=0.0"]["im_p1_median"]) > 0
    assert "not run: " in (out / "screen.md").read_text()
    # the table rebuilt from the folder alone, running nothing, is the same table
    before = (out / "screen.csv").read_bytes()
    (out / "screen.csv").unlink()
    assert main(["screen", "--report-only", "--out", str(out)]) == 0
    assert (out / "screen.csv").read_bytes() == before


def _row(name, *, explores=True, both=True, babbling=True, fits=True, departures=1, changes=1, im=1000.0,
         evite=1000.0):
    return {"reading": name, "explores": explores, "turns_both_ways": both, "leaves_babbling": babbling,
            "fits_robot": fits, "departures": departures, "changes": changes, "im_p1_median": im,
            "evite_p1_median": evite, "error": ""}


def test_the_rule_takes_the_readings_that_pass_then_the_fewest_departures_changes_and_the_most_coverage():
    from evite.experiment.screen import choose

    rows = [_row("fails 1", explores=False, departures=0), _row("two departures", departures=2),
            _row("one, two changes", changes=2), _row("one, one change, less", im=900.0),
            _row("one, one change"), {"reading": "broken", "error": "too many clusters"}]
    chosen, candidates = choose(rows)
    assert chosen == "one, one change"
    assert [c["reading"] for c in candidates] == ["one, one change", "one, one change, less", "one, two changes",
                                                   "two departures"]


def test_when_none_passes_every_rule_the_rules_are_taken_in_their_order():
    from evite.experiment.screen import choose

    rows = [_row("only 2, 3 and 4", explores=False, departures=0), _row("1, 2 and 4", babbling=False, departures=3),
            _row("1, 2 and 3", fits=False, departures=2), _row("1, 3 and 4", both=False, departures=0)]
    assert choose(rows)[0] == "1, 2 and 3"  # rule 1 first, then rule 2, then rule 3
    assert choose([{"reading": "x", "error": "e"}]) == (None, [])


def test_departures_count_the_fields_whose_values_the_text_does_not_state():
    from evite.experiment.screen import LITERAL, departures

    first = params.with_reading(params.Config(), "first")
    assert "experiment.measure" in departures(first)  # the first reading counts per epoch
    literal = first.with_values({k: v[0] for k, (v, _) in LITERAL.items() if k in params.field_names()})
    assert departures(literal) == []
    assert departures(literal.with_values({"clusters.kmeans_input": "unique"})) == []
    assert departures(literal.with_values({"clusters.kmeans_input": "eps_centres",
                                           "phase2.motor_vector": "hold"})) == ["clusters.kmeans_input",
                                                                                 "phase2.motor_vector"]


def test_rules_1_and_2_count_the_phase_1_runs_that_explore_and_whose_archive_turns_both_ways(monkeypatch):
    # eight of ten phase-1 runs pass: the reading passes; seven do not
    from evite.experiment import screen

    def rows_of(explore, both):
        return lambda config, root, results: [
            {"arena": "easy", "explores": k < explore, "left": 1, "right": int(k < both), "pinned": ""}
            for k in range(10)]

    base = params.preset("screen")
    for explore, both, verdict in ((8, 8, (True, True)), (7, 9, (False, True)), (10, 7, (True, False))):
        monkeypatch.setattr(screen, "phase1_rows", rows_of(explore, both))
        row = screen.summarise("r", base, [], base=base, phase1_root=Path("unused"))
        assert (row["explores"], row["turns_both_ways"]) == verdict
        assert (row["explores_runs"], row["both_ways_runs"], row["phase1_runs"]) == (explore, both, 10)
