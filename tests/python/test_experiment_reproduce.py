"""A tiny reproduction end to end: outputs, resume after a kill, the explore and sweep commands."""

import csv
import json
import shutil
import subprocess

import numpy as np
import pytest

pytestmark = pytest.mark.slow

from evite import arenas
from evite.cli import main
from evite.executors import LocalExecutor, ProcessExecutor
from evite.experiment import one_run, report, schedule
from evite.experiment.reproduce import reproduce
from evite.params import Config, read_toml

TINY = Config().with_values({
    "experiment.arenas": ("easy", "maze"), "experiment.runs": 2, "experiment.epochs": 3, "sim.steps": 150,
    "experiment.snapshot_epoch": 2, "seed": 3, "phase1.generations": 2, "phase1.offspring": 4, "phase1.parents": 2,
    "phase1.archive_epochs": 1, "clusters.restarts": 1, "phase2.lam": 40, "phase2.mu": 10,
    # one phase 1 of one lineage per arena, shared by its runs: the layout these tests read (phase1/ARENA/)
    "experiment.phase1_runs": "shared", "phase1.lineages": 1})


class Killed(Exception):
    pass


class KillingExecutor(LocalExecutor):
    """Runs in-process and dies after a number of rollouts or finished runs, as a killed job would."""

    def __init__(self, *, rollouts=None, runs=None):
        self.rollouts, self.runs = rollouts, runs

    def rollout(self, spec, genomes, seeds):
        if self.rollouts is not None:
            if self.rollouts == 0:
                raise Killed()
            self.rollouts -= 1
        return super().rollout(spec, genomes, seeds)

    def map_unordered(self, fn, items):
        for item in items:
            if self.runs is not None:
                if self.runs == 0:
                    raise Killed()
                self.runs -= 1
            yield fn(item)


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "a"
    reproduce(TINY, out, executor=LocalExecutor(), progress=False)
    return out


def test_every_output_file_is_written_and_the_csv_parses(done):
    for name in ("table1.md", "table1.csv", "stats.md", "fig2.png", "fig3.png", "config.toml", "timing.json"):
        assert (done / name).is_file(), name
    rows = list(csv.DictReader((done / "table1.csv").open()))
    assert list(rows[0]) == report.TABLE1_COLUMNS
    # easy: curiosity, im, evite, the two references; maze: the same and the control whose phase 1 ran on maze
    assert [(r["arena"], r["method"]) for r in rows] == [
        ("easy", "curiosity"), ("easy", "im"), ("easy", "evite"), ("easy", "braitenberg"), ("easy", "random"),
        ("maze", "curiosity"), ("maze", "im"), ("maze", "evite"), ("maze", "evite_local"), ("maze", "braitenberg"),
        ("maze", "random")]
    for r in rows:
        assert int(r["runs"]) == 2 and int(r["epochs"]) == 3
        assert float(r["p1_median"]) > 0 and float(r["p2_mean"]) <= float(r["p1_mean"])
        assert int(r["n_s"]) >= 1 and int(r["n_a"]) >= 1
    assert read_toml(done / "config.toml") == TINY
    assert "Mann" in (done / "stats.md").read_text()
    assert (done / "runs" / "maze" / "evite" / "run00.evtab").is_file()


def test_report_rebuilds_the_folder_under_every_measure_without_rerunning_it(done, tmp_path, capsys):
    out = tmp_path / "rep"
    shutil.copytree(done, out)
    before = {n: (out / n).read_bytes() for n in ("table1.csv", "stats.md", "measures.md", "phase1.md")}
    (out / "phase1.md").unlink()
    assert main(["report", str(out)]) == 0  # the config's measure: the folder's own report, the same bytes
    assert {n: (out / n).read_bytes() for n in before} == before  # phase1.md too, from the folder's phase 1
    assert main(["report", str(out), "--measure", "all"]) == 0
    capsys.readouterr()
    for m in report.MEASURE_ORDER:
        if m == TINY.experiment.measure:
            continue
        dest = out / f"measure-{m}"
        assert (dest / "table1.md").read_text().startswith(f"# Table 1 ({report.MEASURE_NAMES[m]})")
        assert report.MEASURE_NAMES[m] in (dest / "stats.md").read_text().splitlines()[0]
        rows = list(csv.DictReader((dest / "table1.csv").open()))
        assert {r["measure"] for r in rows} == {m}
    # each measure's p1 median is the median of the run files' counts under it (the config's: the folder's own)
    for m, key in (("run", "p1_run"), ("footprint", "p1")):
        dest = out if m == TINY.experiment.measure else out / f"measure-{m}"
        rows = {(r["arena"], r["method"]): r for r in csv.DictReader((dest / "table1.csv").open())}
        p1 = np.concatenate([np.load(f)[key] for f in sorted((out / "runs" / "easy" / "im").glob("run*.npz"))])
        assert float(rows[("easy", "im")]["p1_median"]) == pytest.approx(np.median(p1), abs=1e-4)
    # the mechanism table is in stats.md, with a row per (arena, method)
    stats = (out / "stats.md").read_text()
    assert "## What the robot does" in stats and "| maze | EvITE, phase 1 on this arena |" in stats
    # a folder missing a run file is refused, naming the folder and how to finish it
    (out / "runs" / "easy" / "im" / "run01.npz").unlink()
    assert main(["report", str(out), "--measure", "run"]) == 2
    err = capsys.readouterr().err
    assert "1 of 22 run files are missing" in err and "--resume" in err


def test_a_killed_reproduction_resumes_to_the_same_results(done, tmp_path):
    out = tmp_path / "b"
    with pytest.raises(Killed):  # dies inside phase 1 (after one generation)
        reproduce(TINY, out, executor=KillingExecutor(rollouts=1), progress=False)
    with pytest.raises(ValueError, match="already holds a reproduction"):
        reproduce(TINY, out, executor=LocalExecutor(), progress=False)
    with pytest.raises(Killed):  # resumed, dies again among the runs
        reproduce(TINY, out, executor=KillingExecutor(runs=5), resume=True, progress=False)
    assert 0 < len(list((out / "runs").rglob("run*.npz"))) < 22
    reproduce(TINY, out, executor=LocalExecutor(), resume=True, progress=False)
    assert (out / "table1.csv").read_bytes() == (done / "table1.csv").read_bytes()
    assert (out / "stats.md").read_bytes() == (done / "stats.md").read_bytes()


def test_resume_with_another_config_is_refused(done, tmp_path):
    out = tmp_path / "c"
    shutil.copytree(done, out)
    with pytest.raises(ValueError, match="another config.*experiment.runs"):
        reproduce(TINY.with_values({"experiment.runs": 3}), out, executor=LocalExecutor(), resume=True, progress=False)


def test_a_resumed_reproduction_runs_only_the_phase_1s_it_did_not_find_finished(done, tmp_path, monkeypatch):
    out = tmp_path / "d"
    shutil.copytree(done, out)
    finished = sorted(p.parent for p in (out / "phase1").rglob("archive.npz"))
    assert len(finished) >= 2
    # one phase 1 without its archive: started (its checkpoint is there), not finished
    (finished[0] / "archive.npz").unlink()
    calls = []
    real = schedule.run_evolution

    def recording(config, d, **kw):
        calls.append((d, kw["resume"]))
        return real(config, d, **kw)

    monkeypatch.setattr(schedule, "run_evolution", recording)
    reproduce(TINY, out, executor=LocalExecutor(), resume=True, progress=False)
    assert calls == [(finished[0], True)]
    assert (finished[0] / "archive.npz").read_bytes() == (done / finished[0].relative_to(out) / "archive.npz").read_bytes()
    assert (out / "table1.csv").read_bytes() == (done / "table1.csv").read_bytes()


def test_explore_then_the_binary_on_its_initial_tables_gives_its_numbers(done, tmp_path, capsys, controller_binary):
    p1 = done / "phase1" / "easy"
    out = tmp_path / "ex"
    assert main(["explore", "--methods", "evite", "--arenas", "maze", "--phase1", str(p1), "--epochs", "3", "--steps", "200",
                 "--seed", "12", "--lam", "40", "--mu", "10", "--restarts", "1", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out.splitlines()[0])
    assert summary["method"] == "evite" and summary["n_s"] >= 1
    rows = list(csv.DictReader((out / "epochs.csv").open()))
    assert len(rows) == 3 and all(sum(int(r[k]) for k in ("babbling", "curious", "exploratory")) == 200 for r in rows)
    maze = str(arenas.arena_path("maze"))
    got = subprocess.run([controller_binary, "sim", "--table", str(out / "tables-initial.evtab"), "--arena", maze, "--epochs", "3",
                          "--steps", "200", "--seed", "12"], capture_output=True, text=True, check=True).stdout.splitlines()
    assert got[1:] == [f"{r['epoch']},{r['p1']},{r['p2']},{r['collisions']}" for r in rows]
    assert (out / "tables.evtab").stat().st_size > 0
    # at another step than the default, the binary gives the run's numbers with the run's --time-step
    out32 = tmp_path / "ex32"
    assert main(["explore", "--methods", "evite", "--arenas", "maze", "--phase1", str(p1), "--epochs", "3", "--steps", "200",
                 "--seed", "12", "--lam", "40", "--mu", "10", "--restarts", "1", "--time-step", "0.032",
                 "--out", str(out32)]) == 0
    assert read_toml(out32 / "config.toml").sim.time_step == 0.032
    rows32 = [f"{r['epoch']},{r['p1']},{r['p2']},{r['collisions']}" for r in csv.DictReader((out32 / "epochs.csv").open())]
    binary = [controller_binary, "sim", "--table", str(out32 / "tables-initial.evtab"), "--arena", maze, "--epochs", "3",
              "--steps", "200", "--seed", "12"]
    assert subprocess.run([*binary, "--time-step", "0.032"], capture_output=True, text=True,
                          check=True).stdout.splitlines()[1:] == rows32
    assert subprocess.run(binary, capture_output=True, text=True, check=True).stdout.splitlines()[1:] != rows32


def test_explore_refuses_a_directory_that_is_not_a_phase1_run(tmp_path, capsys):
    assert main(["explore", "--methods", "im", "--phase1", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "not a finished phase-1 run directory" in capsys.readouterr().err


def test_sweep_of_alpha_writes_one_row_per_value_arena_and_method(done, tmp_path, monkeypatch, capsys):
    from evite import params

    tiny = {k: v for k, v in TINY.to_dict().items() if v != Config().get(k)}
    monkeypatch.setitem(params.PRESETS, "quick", tiny)
    out = tmp_path / "sw"
    assert main(["sweep", "--preset", "quick", "--param", "phase2.alpha", "--values", "0,1", "--executor", "local",
                 "--no-progress", "--out", str(out)]) == 0
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [(r["phase2.alpha"], r["arena"], r["method"]) for r in rows] == [
        (a, ar, m) for a in ("0.0", "1.0") for ar in ("easy", "maze") for m in ("im", "evite")]
    assert (out / "alpha=0.0" / "table1.csv").is_file() and (out / "phase1" / "easy" / "archive.npz").is_file()
    # a value's reproduction replays from the phase 1 the sweep shares, above it
    capsys.readouterr()
    assert main(["replay", str(out / "alpha=1.0"), "--arenas", "maze", "--out", str(tmp_path / "p.html"),
                 "--no-progress"]) == 0
    assert capsys.readouterr().out.count("recorded") == 2


def test_each_coverage_measure_reads_its_own_counts(done):
    from evite.experiment.results import load_result

    for f in sorted((done / "runs").rglob("run*.npz")):
        foot, centre, run = (load_result(f, m) for m in ("footprint", "centre", "run"))
        # the run's count only grows and bounds every epoch's; the centre enters fewer squares than the disk covers
        assert (np.diff(run.p1) >= 0).all() and (run.p1 >= foot.p1).all() and (run.p2 <= run.p1).all()
        assert (centre.p1 <= foot.p1).all() and (centre.p1 > 0).all()


def test_readings_that_share_the_world_share_their_reference_runs(done, tmp_path, monkeypatch):
    shared = tmp_path / "references"
    ran = []
    real = one_run.run_controller

    def counting(arena, controller, **kw):
        ran.append(type(controller).__name__)
        return real(arena, controller, **kw)

    monkeypatch.setattr(one_run, "run_controller", counting)
    # the first reading runs its references and leaves them in the shared folder
    reproduce(TINY, tmp_path / "a", executor=LocalExecutor(), progress=False, phase1_root=done,
              references_root=shared)
    first = len(ran)
    assert ran.count("BraitenbergController") == 4 and ran.count("RandomController") == 4
    assert len(list(shared.glob("*/*/run*.npz"))) == 8
    # a reading that changes phase 2 alone runs its learning methods and reads every reference run
    other = TINY.with_values({"phase2.alpha": 0.25})
    reproduce(other, tmp_path / "b", executor=LocalExecutor(), progress=False, phase1_root=done,
              references_root=shared)
    assert "BraitenbergController" not in ran[first:] and "RandomController" not in ran[first:]
    assert len(ran) - first == first - 8
    # what it read is what the reproduction without sharing ran, array for array, under its own config's hash
    for arena in TINY.experiment.arenas:
        for method in ("braitenberg", "random"):
            for run in (0, 1):
                mine = np.load(tmp_path / "b" / "runs" / arena / method / f"run{run:02d}.npz")
                alone = np.load(done / "runs" / arena / method / f"run{run:02d}.npz")
                for k in alone.files:
                    if k != "config_sha256":
                        assert np.array_equal(mine[k], alone[k]), (arena, method, run, k)
                assert str(mine["config_sha256"]) != str(alone["config_sha256"])
    # a reading of another world shares nothing with them
    moved = TINY.with_values({"sim.motor_noise": 0.1})
    reproduce(moved, tmp_path / "c", executor=LocalExecutor(), progress=False, phase1_root=tmp_path / "p1c",
              references_root=shared)
    assert len(list(shared.glob("*/*/run*.npz"))) == 16


def test_a_damaged_shared_reference_run_is_named(done, tmp_path):
    from evite.experiment.one_run import reference_path
    from evite.readback import BadFile

    shared = tmp_path / "references"
    reproduce(TINY, tmp_path / "a", executor=LocalExecutor(), progress=False, phase1_root=done, references_root=shared)
    victim = reference_path(shared, TINY, "maze", "random", 1)
    victim.write_bytes(b"not a zip")
    with pytest.raises(BadFile, match="shared reference run"):
        reproduce(TINY, tmp_path / "b", executor=LocalExecutor(), progress=False, phase1_root=done,
                  references_root=shared)


def _outputs(folder):
    """Every file of a reproduction folder but its wall times, by name relative to it (the folder's own path,
    which a replay page names, replaced)."""
    return {p.relative_to(folder).as_posix(): p.read_bytes().replace(str(folder).encode(), b"OUT")
            for p in sorted(folder.rglob("*")) if p.is_file() and p.name != "timing.json"}


def test_a_pool_that_overlaps_the_stages_writes_the_bytes_of_one_process(tmp_path):
    # with worker processes, each k-means' restarts run side by side on them, and the replay pages' runs during
    # the report: the same files, byte for byte, as one process doing each stage in turn
    reproduce(TINY, tmp_path / "one", executor=LocalExecutor(), progress=False, replay_pages=True)
    with ProcessExecutor(workers=2) as pool:
        assert pool.apart
        reproduce(TINY, tmp_path / "pool", executor=pool, progress=False, replay_pages=True)
    one, pool = _outputs(tmp_path / "one"), _outputs(tmp_path / "pool")
    assert sorted(one) == sorted(pool) and any(k.startswith("replay-") for k in one)
    assert any("discretisation-" in k for k in one)
    differ = [k for k in one if one[k] != pool[k]]
    assert differ == []
    # every stage counts its own time, the pages' during the report: together more than the wall time is possible
    t = json.loads((tmp_path / "pool" / "timing.json").read_text())
    assert all(t["stage_seconds"][k] > 0 for k in ("phase1", "kmeans", "phase2", "report", "replay_pages"))


class Apart(LocalExecutor):
    """An in-process executor that says its tasks run apart: what this process hands to its background thread
    then runs on that thread."""

    apart = True


def test_progress_bars_only_show_the_schedule_they_do_not_change_it(tmp_path, capsys):
    # with bars or without, the same work goes to the executor in the same order from the same thread: each
    # k-means in turn after its phase 1, its restarts side by side on workers that are processes of their own and
    # here otherwise (each limits its process's thread pools while it runs), then the runs, then the replay pages
    # from the background thread (with workers apart) while the report is written; and the files are the same bytes
    import threading

    class Recording(LocalExecutor):
        workers = 2

        def __init__(self):
            self.calls = []

        def map_unordered(self, fn, items):
            items = list(items)
            self.calls.append((fn.__name__, threading.current_thread().name, len(items)))
            return super().map_unordered(fn, items)

    class Processes(Recording):
        apart = True

    for kind in (Recording, Processes):
        shown, hidden = kind(), kind()
        reproduce(TINY, tmp_path / "bars", executor=shown, progress=True, replay_pages=True)
        err = capsys.readouterr().err
        reproduce(TINY, tmp_path / "none", executor=hidden, progress=False, replay_pages=True)
        assert capsys.readouterr().err == ""
        assert shown.calls == hidden.calls, kind.__name__
        fns = [fn for fn, _, _ in shown.calls]
        restarts = TINY.clusters.restarts
        if kind is Processes:
            # two phase 1s (easy, and maze for evite_local), each k-means' two spaces
            assert fns[:4] == ["kmeans_restart"] * 4 and all(n == restarts for _, _, n in shown.calls[:4])
            assert shown.calls[-1] == ("replay_panel", "evite-background", shown.calls[-1][2])
        else:
            assert "kmeans_restart" not in fns and shown.calls[-1][:2] == ("replay_panel", "MainThread")
        assert fns[-2] == "timed_run"
        assert "k-means sensors" in err and "runs" in err and "(the replay pages' runs meanwhile)" in err
        assert _outputs(tmp_path / "bars") == _outputs(tmp_path / "none")
        shutil.rmtree(tmp_path / "bars")
        shutil.rmtree(tmp_path / "none")


def test_an_error_in_work_handed_to_the_background_reaches_the_caller(tmp_path, monkeypatch):
    def no_pages(*a, **kw):
        raise RuntimeError("a replay differs from its run file")

    monkeypatch.setattr(schedule, "reproduction_pages", no_pages)
    with pytest.raises(RuntimeError, match="differs from its run file"):
        reproduce(TINY, tmp_path / "b", executor=Apart(), progress=False, replay_pages=True)
    assert (tmp_path / "b" / "table1.csv").is_file()  # the report was written meanwhile


def test_with_progress_bars_the_replay_pages_run_during_the_report_and_its_bar_says_so(tmp_path, monkeypatch, capsys):
    # the report waits until the pages have begun: it returns only if they run beside it, not after it
    import threading

    begun = threading.Event()
    real_pages, real_report = schedule.reproduction_pages, schedule.write_report

    def pages(*a, **kw):
        begun.set()
        return real_pages(*a, **kw)

    def report(*a, **kw):
        assert begun.wait(30), "the replay pages did not begin during the report"
        return real_report(*a, **kw)

    monkeypatch.setattr(schedule, "reproduction_pages", pages)
    monkeypatch.setattr(schedule, "write_report", report)
    reproduce(TINY, tmp_path / "a", executor=Apart(), progress=True, replay_pages=True)
    err = capsys.readouterr().err
    assert "report: Table 1, stats, Fig. 2 and Fig. 3 (the replay pages' runs meanwhile)" in err
    assert "replay pages: run 0 of every method at the last epoch, checked" in err
    assert list((tmp_path / "a").glob("replay-*.html"))


def test_phase1_md_gives_each_phase_1_runs_curiosity_beside_random_actions_and_its_archive(done):
    from evite.experiment.phase1_outcomes import phase1_rows
    from evite.experiment.results import load_measures

    results = load_measures(TINY, done)[TINY.experiment.measure]
    rows = phase1_rows(TINY, done, results)
    assert [(r["arena"], r["run"]) for r in rows] == [("easy", "shared"), ("maze", "shared")]
    # Curiosity is measured where phase 1 learned; the control's phase 1 has no Curiosity of its own
    files = sorted((done / "runs" / "easy" / "curiosity").glob("run*.npz"))
    assert rows[0]["curiosity_p1"] == np.median(np.concatenate([np.load(f)["p1_run"] for f in files]))
    rnd = sorted((done / "runs" / "easy" / "random").glob("run*.npz"))
    assert rows[0]["random_p1"] == np.median(np.concatenate([np.load(f)["p1_run"] for f in rnd]))
    assert rows[0]["explores"] == (rows[0]["curiosity_p1"] >= 2000 and rows[0]["curiosity_p1"] > rows[0]["random_p1"])
    assert np.isnan(rows[1]["curiosity_p1"]) and rows[1]["explores"] is None  # shown as "—", not "no"
    # the action clusters counted are the discretisation's
    from evite.phase2.discretise import discretisation_path, load_discretisation

    disc = load_discretisation(discretisation_path(done / "phase1" / "easy", TINY))
    assert rows[0]["left"] + rows[0]["straight"] + rows[0]["right"] == disc.n_a
    text = (done / "phase1.md").read_text()
    table = [line for line in text.splitlines() if line.startswith("| easy") or line.startswith("| maze")]
    assert len(table) == 2 and table[0].split(" | ")[2] == f"{rows[0]['curiosity_p1']:.0f}"
    assert f"explores in {int(rows[0]['explores'])} of 1 phase-1 runs measured" in text
