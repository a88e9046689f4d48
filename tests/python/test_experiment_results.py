"""What a reproduction's run files give (evite.experiment.results), in the fast suite, on copies of the small
reproduction: a run file read under each measure, the refusals of a file cut short or written before a measure, and
``evite report``'s folders (the config's measure, another, all of them, or into --out), with phase1.md where the
folder holds its phase 1. (test_experiment_reproduce reports a reproduction as it runs.)"""

import shutil

import numpy as np
import pytest

from evite.experiment.layout import MEASURES, result_paths
from evite.experiment.report import MEASURE_ORDER
from evite.experiment.results import load_measures, load_result, read_result, report_folder, write_report
from evite.params import read_toml
from evite.readback import BadFile


@pytest.fixture
def folder(small_reproduction, tmp_path):
    """A copy of the small reproduction, its config, and its run files in the report's order."""
    d = tmp_path / "repro"
    shutil.copytree(small_reproduction, d)
    config = read_toml(d / "config.toml")
    return d, config, result_paths(config, d)


def _without(path, *keys):
    with np.load(path) as z:
        kept = {k: z[k] for k in z.files if k not in keys}
    with open(path, "wb") as f:
        np.savez(f, **kept)


def test_a_run_file_gives_each_measures_counts(folder):
    d, config, paths = folder
    with np.load(paths[0]) as z:
        for m, (k1, k2) in MEASURES.items():
            r = load_result(paths[0], m, config=config)
            assert r.measure == m and (r.arena, r.method, r.run) == ("easy", "curiosity", 0)
            np.testing.assert_array_equal(r.p1, z[k1])
            np.testing.assert_array_equal(r.p2, z[k2])
    with pytest.raises(TypeError):
        load_result(paths[0], "run", config)  # the config is named


def test_a_file_written_before_a_measure_reads_under_the_others_and_is_refused_under_it(folder):
    d, config, paths = folder
    _without(paths[0], "p2_centre")
    assert load_result(paths[0], "run").measure == "run"
    with pytest.raises(ValueError, match=r"run00.npz: written before the centre measure was recorded: rerun it"):
        load_result(paths[0], "centre")
    _without(paths[1], "p1_centre")
    with pytest.raises(ValueError, match="written before the centre measure was recorded"):
        load_result(paths[1], "centre")
    # every measure's counts but p1_run may be missing; p1_run, which the report always reads, may not
    assert "p1_run" in read_result(paths[0]).files
    _without(paths[2], "p1_run")
    with pytest.raises(BadFile, match="p1_run"):
        read_result(paths[2])


def test_missing_run_files_are_counted_and_the_first_named_with_the_command_that_finishes_them(folder):
    d, config, paths = folder
    for p in paths[1:]:
        p.unlink()
    with pytest.raises(FileNotFoundError) as e:
        load_measures(config, d)
    assert str(e.value) == (f"{d}: {len(paths) - 1} of {len(paths)} run files are missing (first: {paths[1]}); finish "
                            f"the reproduction with evite reproduce --config {d / 'config.toml'} --out {d} --resume")


def _report_files(d):
    return {p.name: p.read_bytes() for p in d.iterdir() if p.is_file() and p.suffix in (".csv", ".md")}


def test_report_rewrites_the_folders_own_report_under_its_measure_with_its_phase1(folder):
    d, config, _ = folder
    before = _report_files(d)
    assert "phase1.md" in before and "table1.csv" in before and "measures.md" in before
    for p in ("table1.csv", "phase1.md"):
        (d / p).unlink()
    assert report_folder(d) == [d]
    assert _report_files(d) == before
    assert report_folder(d, measure=config.experiment.measure) == [d]
    assert _report_files(d) == before


def test_another_measure_goes_beside_it_or_into_out_and_all_writes_every_one(folder, tmp_path):
    d, config, _ = folder
    other = next(m for m in MEASURE_ORDER if m != config.experiment.measure)
    assert report_folder(d, measure=other) == [d / f"measure-{other}"]
    assert {"table1.csv", "stats.md", "measures.md", "phase1.md"} <= set(_report_files(d / f"measure-{other}"))
    assert report_folder(d, measure=other, out=tmp_path / "mine") == [tmp_path / "mine"]
    assert _report_files(tmp_path / "mine") == _report_files(d / f"measure-{other}")
    every = [d if m == config.experiment.measure else d / f"measure-{m}" for m in MEASURE_ORDER]
    assert report_folder(d, measure="all") == every
    assert report_folder(d, measure="".join(["al", "l"])) == every  # as the command line gives it: not a literal
    with pytest.raises(ValueError, match=r"--out takes one measure: with --measure all each goes to DIR/measure-NAME/"):
        report_folder(d, measure="all", out=tmp_path / "x")
    with pytest.raises(TypeError):
        report_folder(d, other)  # the measure is named
    with pytest.raises(TypeError):
        write_report(config, d, other)


def test_a_folder_without_its_finished_phase_1_gets_no_phase1_md(folder):
    d, config, _ = folder
    (d / "phase1.md").unlink()
    (d / "phase1" / "easy" / "best.npz").unlink()  # as a sweep's value, whose phase 1 the sweep holds
    report_folder(d)
    assert (d / "table1.csv").is_file() and not (d / "phase1.md").exists()
