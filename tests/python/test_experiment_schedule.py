"""When and where a reproduction's stages run and what timing.json says of them (evite.experiment.schedule), in the
fast suite, on copies of the small reproduction: the stages' and methods' seconds, a resumed phase 2 that makes only
the runs it lacks, the k-means on the workers only when they are processes of their own, the work handed to the
background thread, and the peak memory. (test_experiment_reproduce runs whole reproductions, with a process pool too.)"""

import json
import resource
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import wait

import pytest

from evite.experiment import schedule
from evite.experiment.layout import result_paths
from evite.experiment.plan import check_reproduction
from evite.experiment.schedule import STAGES, _Background, _phase2, discretise_here, peak_rss_mib, run_stages
from evite.params import read_toml
from evite.phase2.discretise import discretisation_path
from evite.readback import BadFile


class Inline:
    """An executor as a user may write one, with no evite.executors base: its tasks run here, in turn."""

    apart = False

    def __init__(self):
        self.calls = 0

    def map_unordered(self, fn, items):
        self.calls += 1
        for item in items:
            yield fn(item)


class Apart(Inline):
    """The same, saying its tasks run apart (as a process pool's do)."""

    apart = True


@pytest.fixture
def folder(small_reproduction, tmp_path):
    d = tmp_path / "repro"
    shutil.copytree(small_reproduction, d)
    return d, read_toml(d / "config.toml")


def test_timing_json_gives_each_stage_and_each_methods_phase2_seconds(small_reproduction):
    config = read_toml(small_reproduction / "config.toml")
    t = json.loads((small_reproduction / "timing.json").read_text())
    stages, per_method = t["stage_seconds"], t["phase2_worker_seconds"]
    assert list(stages) == list(STAGES) and all(stages[k] > 0 for k in STAGES)  # the fixture made its pages
    assert sum(stages.values()) <= t["wall_seconds"] <= sum(stages.values()) + 30
    assert list(per_method) == list(config.experiment.methods) and all(v > 0 for v in per_method.values())
    # one worker in this process: the runs' own seconds fit in the stage that ran them
    assert sum(per_method.values()) <= stages["phase2"] and t["workers"] == 1
    runs = len(result_paths(config, small_reproduction))
    assert t["phase2_runs"] == runs and t["phase2_robot_steps"] == runs * config.experiment.epochs * config.sim.steps
    # the peak memory of the largest process, in MiB: more than a Python with numpy takes, at most the largest
    # peak this test process or its ended children have reached by now (peaks only grow)
    now = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
    assert 30 < t["peak_rss_mib"] <= now / 1024


def test_a_resumed_call_on_a_finished_folder_runs_nothing_again_and_says_so(folder, capsys):
    d, config = folder
    before = {p: p.read_bytes() for p in result_paths(config, d)}
    p1, finished = check_reproduction(config, d, resume=True, phase1_root=d)
    assert finished == set(p1)
    executor = Inline()  # no workers attribute: one worker
    t0 = time.perf_counter()
    run_stages(config, d, p1, finished, executor=executor, progress=True, phase1_root=d, references_root=None,
               replay_pages=False, t0=t0)
    took = time.perf_counter() - t0
    bars = capsys.readouterr().err
    assert "report: Table 1, stats, Fig. 2 and Fig. 3" in bars and "replay pages" not in bars
    t = json.loads((d / "timing.json").read_text())
    assert t["phase2_runs"] == 0 and t["workers"] == 1 and executor.calls == 1  # phase 2's, with nothing to do
    assert all(v == 0 for v in t["phase2_worker_seconds"].values()) and t["stage_seconds"]["replay_pages"] == 0
    assert 0 < sum(t["stage_seconds"].values()) <= t["wall_seconds"] <= took
    assert t["phase2_robot_steps"] == len(before) * config.experiment.epochs * config.sim.steps
    assert {p: p.read_bytes() for p in before} == before
    with pytest.raises(TypeError):  # every option is named
        run_stages(config, d, p1, finished, executor, False, d, None, False, t0)


def test_with_replay_pages_the_reports_bar_says_they_run_meanwhile(folder, capsys):
    d, config = folder
    for page in d.glob("replay-*.html"):
        page.unlink()
    p1, finished = check_reproduction(config, d, resume=True, phase1_root=d)
    r = run_stages(config, d, p1, finished, executor=Inline(), progress=True, phase1_root=d, references_root=None,
                   replay_pages=True, t0=time.perf_counter())
    bars = capsys.readouterr().err
    assert "report: Table 1, stats, Fig. 2 and Fig. 3 (the replay pages' runs meanwhile)" in bars
    assert "replay pages: run 0 of every method at the last epoch, checked" in bars
    assert (d / "replay-easy.html").is_file() and "replay-easy.html" in r["paths"]
    assert json.loads((d / "timing.json").read_text())["stage_seconds"]["replay_pages"] > 0


def test_a_resumed_phase_2_checks_the_run_files_it_finds_then_makes_only_the_missing_ones(folder, monkeypatch,
                                                                                          capsys):
    d, config = folder
    p1, _ = check_reproduction(config, d, resume=True, phase1_root=d)
    paths = result_paths(config, d)
    reached = []
    monkeypatch.setattr(schedule, "reach", reached.append)
    paths[1].unlink()
    per_method = dict.fromkeys(config.experiment.methods, 0.0)
    stages = {}
    assert _phase2(config, d, p1, Inline(), None, per_method, stages, True) == 1
    assert paths[1].is_file() and reached == [f"runs:{len(paths)}"] and stages["phase2"] > 0
    made = config.experiment.methods[1]
    assert per_method[made] > 0 and all(v == 0 for m, v in per_method.items() if m != made)
    assert f"{len(paths)}/{len(paths)}" in capsys.readouterr().err.splitlines()[-1].split("|")[-1]
    # a run file found is checked before any run is made
    paths[0].unlink()
    paths[2].write_bytes(b"not a run file")
    with pytest.raises(BadFile, match=str(paths[2].name)):
        _phase2(config, d, p1, Inline(), None, per_method, stages, False)
    assert not paths[0].exists()


def test_k_means_restarts_go_to_the_workers_only_when_they_run_apart(folder):
    d, config = folder
    phase1 = d / "phase1" / "easy"
    disc = discretisation_path(phase1, config)
    kept = disc.read_bytes()
    for executor in (Inline(), Apart()):
        disc.unlink()
        discretise_here(phase1, config, executor, False)
        assert disc.read_bytes() == kept and executor.calls == (2 if executor.apart else 0)  # sensors, motors


def test_background_work_runs_at_once_here_unless_the_executor_runs_apart():
    here = threading.get_ident()
    with _Background(Inline()) as b:
        f = b.run(lambda x: (x, threading.get_ident()), 3)
        assert f.done() and f.result() == (3, here)
    order = []
    with _Background(Apart()) as b:
        futures = [b.run(lambda k: (time.sleep(0.01 * (3 - k)), order.append(k)), k) for k in range(3)]
        failed = b.run(lambda: 1 / 0)
        after = b.run(order.append, "after")
    # leaving waits for every piece, run in the order handed out on a thread of its own; an error goes to its future
    assert all(f.done() for f in futures) and order == [0, 1, 2, "after"] and after.result() is None
    assert isinstance(failed.exception(), ZeroDivisionError)


def test_an_error_in_the_caller_cancels_the_background_work_not_yet_begun_and_waits_for_none():
    began, go = threading.Event(), threading.Event()
    with pytest.raises(RuntimeError, match="the caller's"):
        with _Background(Apart()) as b:
            first = b.run(lambda: (began.set(), go.wait(10))[1])
            second = b.run(lambda: "ran")
            assert began.wait(10)
            raise RuntimeError("the caller's")
    assert not first.done()  # not waited for
    go.set()
    wait([first, second], timeout=10)
    assert first.result() is True and second.cancelled()


def test_work_cancelled_by_its_caller_is_skipped_and_the_next_runs():
    go = threading.Event()
    with _Background(Apart()) as b:
        first = b.run(go.wait, 10)
        skipped = b.run(lambda: "ran")
        last = b.run(lambda: "last")
        assert skipped.cancel()
        go.set()
    assert first.result() is True and skipped.cancelled() and last.result() == "last"


def test_an_interrupted_call_exits_without_waiting_for_its_background_work(tmp_path):
    # the thread is a daemon: a process whose caller failed ends though a piece of work never returns
    script = ("from evite.experiment.schedule import _Background\n"
              "import threading\n"
              "class Apart:\n    apart = True\n"
              "began = threading.Event()\n"
              "with _Background(Apart()) as b:\n"
              "    b.run(lambda: (began.set(), threading.Event().wait()))\n"
              "    began.wait()\n"
              "    raise SystemExit(3)\n")
    r = subprocess.run([sys.executable, "-c", script], timeout=30)  # a thread that is no daemon: a timeout
    assert r.returncode == 3


def test_the_peak_memory_skips_a_thread_or_a_child_that_ended_while_it_read(monkeypatch):
    class Proc:
        """/proc as peak_rss_mib reads it: a thread gone, a child gone, and a child of 4 GiB at its peak."""

        def __init__(self, path):
            self.path = str(path)

        def glob(self, pattern):
            return [Proc("/proc/self/task/1/children"), Proc("/proc/self/task/2/children")]

        def read_text(self):
            if self.path in ("/proc/self/task/1/children", "/proc/111/status"):
                raise FileNotFoundError(self.path)
            if self.path == "/proc/self/task/2/children":
                return "111 222 "
            assert self.path == "/proc/222/status"
            return "Name:\tpython\nVmPeak:\t 9999999 kB\nVmHWM:\t 4194304 kB\n"

    monkeypatch.setattr(schedule, "Path", Proc)
    assert peak_rss_mib() == 4096.0


def test_the_peak_memory_counts_a_live_child_in_mib():
    child = subprocess.Popen([sys.executable, "-c", "import sys; b = b'x' * (200 << 20); print('ready', flush=True); "
                              "sys.stdin.read()"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline() == "ready\n"
        peak = peak_rss_mib()
        assert peak >= 200 and (peak * 1024).is_integer()  # the largest VmHWM, kB, in MiB
    finally:
        child.communicate("")
    assert peak_rss_mib() >= 200  # ended, and waited for: the children's peak
