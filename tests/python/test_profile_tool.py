"""tools/profile.py: perf's call stacks sorted into the parts of a step, on hand-made `perf script` output."""

import collections

import pytest
from conftest import load_tool

# three samples as `perf script -F ip,sym` prints them: a header line, then one frame per line, leaf first
SCRIPT = """python 101
\t    1a b2DynamicTree::Query (inlined)
\t    1b evite::sim::World::ray_distances
\t    1c evite::sim::World::sense
\t    1d evite::sim::run_epoch
\t    1e simulate<evite::driver::EviteDriver<evite::ctl::Controller<24, 12> > >

python 101
\t    2a b2DynamicTree::InsertLeaf
\t    2b b2BroadPhase::MoveProxy
\t    2c b2World::Step
\t    2d evite::sim::World::step
\t    2e evite::sim::run_together

python 101
\t    3a PyImport_ImportModule
\t    3b _start

python 101
\t    4a evite::driver::EviteDriver<evite::ctl::Controller<24, 12> >::act
\t    4b evite::sim::run_epoch
\t    4c simulate<evite::driver::EviteDriver<evite::ctl::Controller<24, 12> > >
"""


@pytest.fixture(scope="module")
def profile():
    return load_tool("profile", "profile_tool")


def test_each_sample_goes_to_the_part_its_frames_below_the_loop_name(profile):
    stacks = list(profile.samples(SCRIPT))
    assert [len(s) for s in stacks] == [5, 5, 2, 3]
    # a tree query under the rays is the rays', not the broadphase's; one under World::step is Box2D's broadphase;
    # a sample outside the loop has no part; the loop's caller (simulate<EviteDriver...>) names no part
    assert [profile.part_of(s) for s in stacks] == ["rays", "box2d: broadphase", None, "controller"]


def test_the_table_gives_shares_of_the_loops_samples_and_the_outside(profile):
    text = profile.table(collections.Counter({"rays": 3, "coverage": 1}), outside=4)
    assert "| rays | 75.0 % |" in text and "| coverage | 25.0 % |" in text and "| noise | 0.0 % |" in text
    assert "4 / 4 (50.0 % outside)" in text


@pytest.mark.slow
def test_the_workloads_run_a_reproductions_tables_and_tasks(small_reproduction, tmp_path, capsys):
    workloads = load_tool("step_workloads", "step_workloads")
    folder = str(small_reproduction)
    # the learned tables of run 0 drive one robot: the last epoch's p1 is printed
    workloads.main(["table", folder, "--arena", "easy", "--method", "evite", "--epochs", "2", "--seed", "5"])
    assert int(capsys.readouterr().out.strip()) > 0
    # run 0 of a method as a worker runs it: the parts' seconds and the steps per second
    workloads.main(["task", folder, "--arena", "easy", "--method", "evite", "--out", str(tmp_path)])
    line = capsys.readouterr().out
    assert line.startswith("evite easy: imports ") and "steps/s" in line and (tmp_path / "task.evtab").is_file()
    # phase 1's ε-assignment of K's readings against the run's centres: the time a reading and the labels' hash,
    # the hash that of the labels a full scan gives
    workloads.main(["assign", str(small_reproduction / "phase1" / "easy"), "--readings", "300", "--repeats", "2"])
    line = capsys.readouterr().out
    assert line.startswith("assign 300 readings against ") and " ns a reading, labels " in line
    import hashlib

    import numpy as np

    from evite import _core

    state, k = np.load(small_reproduction / "phase1" / "easy" / "checkpoint.npz"), \
        np.load(small_reproduction / "phase1" / "easy" / "archive.npz")
    centres = state["fitness_sensor_centres"].astype(np.float32)
    x = _core.sensor_transform(np.ascontiguousarray(k["sensors"].reshape(-1, 8)[:300], np.float32),
                               space=str(state["fitness_sensor_space"]), ir_table=str(state["fitness_ir_table"]))
    eps2, full = np.float32(float(state["fitness_eps"][0]) ** 2), []
    for v in x:  # in order, in float32, dimension 0 first as the C++ sums; a reading past ε founds a centre
        d2 = np.zeros(len(centres), np.float32)
        for k in range(8):
            d2 = d2 + (v[k] - centres[:, k]) ** 2
        if len(centres) and d2.min() <= eps2:
            full.append(int(d2.argmin()))
        else:
            full.append(len(centres))
            centres = np.vstack([centres, v[None, :]])
    full = np.array(full, np.int32)
    assert line.split("labels ")[1].strip() == hashlib.sha256(full.astype(np.int32).tobytes()).hexdigest()[:16]
    workloads.main(["crowd", "--arena", "field", "--robots", "3", "--steps", "50"])
    assert "'robot_steps': 150" in capsys.readouterr().out
