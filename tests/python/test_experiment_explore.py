"""Phase 2 runs: the EvITE controller in the batch runner, table files, and the standalone binary."""

import subprocess

import numpy as np
import pytest

from evite import _core, arenas
from evite.params import Phase2Params
from evite.phase2.explore import (fill_from_archive, load_table_file, make_controller,
                                      run_controller, run_table_file, write_table_file)


class _Disc:
    """A small hand-made discretisation: sensor centres from a Braitenberg trajectory, a 3 x 3 motor grid."""

    def __init__(self, traj):
        s = traj["sensors"].reshape(-1, 8)
        idx = np.linspace(0, len(s) - 1, 12).astype(int)
        self.sensor_centres = np.unique(s[idx], axis=0).astype(np.float32)
        g = np.array([-600.0, 0.0, 600.0], np.float32)
        self.motor_centres = np.array([(a, b) for a in g for b in g], np.float32)
        self.box_lo = self.motor_centres - 300
        self.box_hi = self.motor_centres + 300
        self.eps_sensor = 450.0
        self.eps_motor = 400.0


@pytest.fixture(scope="module")
def setup():
    a = arenas.load("easy")
    traj = _core.simulate(a, _core.BraitenbergController(), epochs=2, steps=400, seed=1, record=True)
    return a, traj, _Disc(traj)


def test_im_controller_explores_and_reports_modes(setup):
    a, _, disc = setup
    c = make_controller(disc, Phase2Params(lam=20, mu=10), run_seed=3)
    r = run_controller(a, c, epochs=3, steps=500, seed=3)
    assert r["p1"].shape == (3,) and (r["p1"] > 0).all()
    assert (r["modes"].sum(axis=1) == 500).all()
    assert r["modes"][0, 0] > 0  # starts babbling
    assert r["modes"][-1, 1] > 0  # curious once windows fill


def test_archive_fill_leaves_windows_filled(setup):
    _, traj, disc = setup
    c = make_controller(disc, Phase2Params(lam=20, mu=10), run_seed=0)
    fill_from_archive(c, traj["sensors"][None], traj["motors"][None])
    # brute force: each trajectory's transitions (i_t, j_t) -> i_{t+1}, windows capped at lam
    counts = np.zeros_like(c.window_sizes())
    for e in range(2):
        i = [c.classify_sensor(s) for s in traj["sensors"][e]]
        j = [c.classify_motor(m) for m in traj["motors"][e]]
        for t in range(399):
            counts[i[t], j[t]] += 1
    np.testing.assert_array_equal(c.window_sizes(), np.minimum(counts, 20))
    assert counts.sum() == 2 * 399


def _transitions(runs, shape):
    """Brute force: each recorded epoch's transitions (i_t, j_t) -> i_{t+1}, counted per (i, j), no transition
    linking two epochs."""
    n = np.zeros(shape, np.int64)
    for r in runs:
        d = r["decision_steps"]
        for e in range(d.shape[0]):
            np.add.at(n, (d[e, :-1, 1], d[e, :-1, 2]), 1)
    return n


def test_same_seed_same_run_and_tables_persist_across_epochs_and_calls(setup):
    a, traj, disc = setup
    lam = 20

    def fresh(seed):
        return make_controller(disc, Phase2Params(lam=lam, mu=10), run_seed=seed)

    def run(c, seed, epochs):
        return _core.simulate(a, c, epochs=epochs, steps=300, seed=seed, record=True)

    np.testing.assert_array_equal(run(fresh(5), 5, 2)["p1"], run(fresh(5), 5, 2)["p1"])
    # across epochs: after two, the windows hold every transition of both (capped at lam), not the second's alone
    c = fresh(5)
    first = run(c, 5, 2)
    shape = c.window_sizes().shape
    both = np.minimum(_transitions([first], shape), lam)
    second_alone = np.minimum(_transitions([{"decision_steps": first["decision_steps"][1:]}], shape), lam)
    assert not np.array_equal(both, second_alone)
    np.testing.assert_array_equal(c.window_sizes(), both)
    # across calls: a second call goes on from the tables the first left, so it babbles less than a fresh
    # controller in the same world (babbling ends where a state's table has its counts, whatever was drawn)
    then = run(c, 6, 1)
    np.testing.assert_array_equal(c.window_sizes(), np.minimum(_transitions([first, then], shape), lam))
    alone = run(fresh(5), 6, 1)
    assert then["modes"][0, 0] < alone["modes"][0, 0]


def test_binary_sim_gives_the_python_numbers(setup, tmp_path, controller_binary):
    a, traj, disc = setup
    c = make_controller(disc, Phase2Params(lam=20, mu=10), run_seed=0)
    fill_from_archive(c, traj["sensors"][None], traj["motors"][None])
    table = write_table_file(c, tmp_path / "t.evtab")
    py = run_table_file(table, a, epochs=3, steps=400, seed=17)
    out = subprocess.run([controller_binary, "sim", "--table", str(table), "--arena", a.source, "--epochs", "3", "--steps", "400",
                          "--seed", "17"], capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0] == "epoch,p1,p2,collisions"
    rows = [tuple(int(v) for v in line.split(",")) for line in out[1:]]
    assert rows == [(e, py["p1"][e], py["p2"][e], py["collisions"][e]) for e in range(3)]


def test_binary_sim_takes_every_world_option_as_python_does(setup, tmp_path, controller_binary):
    # the world options of a run (sim.time_step, ...) as the binary's flags give the Python numbers of that world,
    # and not those of the default world
    a, traj, disc = setup
    c = make_controller(disc, Phase2Params(lam=20, mu=10), run_seed=0)
    fill_from_archive(c, traj["sensors"][None], traj["motors"][None])
    table = write_table_file(c, tmp_path / "t.evtab")
    world = {"time_step": 0.032, "motor_noise": 0.1, "ir_noise_scale": 0.5, "ir_table": "webots6",
             "contact": "friction", "wall_friction": 0.4}
    flags = [x for k, v in world.items() for x in ("--" + k.replace("_", "-"), str(v))]

    def binary(*extra):
        out = subprocess.run([controller_binary, "sim", "--table", str(table), "--arena", a.source, "--epochs", "3",
                              "--steps", "400", "--seed", "17", *extra], capture_output=True, text=True, check=True)
        return [tuple(int(v) for v in line.split(",")) for line in out.stdout.splitlines()[1:]]

    def python(world):
        py = run_table_file(table, a, epochs=3, steps=400, seed=17, world=world)
        return [(e, py["p1"][e], py["p2"][e], py["collisions"][e]) for e in range(3)]

    assert binary(*flags) == python(world)
    assert binary(*flags) != python(None)
    # one option away from its default, the rest at the defaults: the binary's defaults are Python's
    assert binary("--time-step", "0.032") == python({"time_step": 0.032}) != python(None)
    assert binary() == python(None)


def test_binary_loop_answers_each_line_and_refuses_bad_lines(setup, tmp_path, controller_binary):
    _, traj, disc = setup
    c = make_controller(disc, Phase2Params(lam=20, mu=10), run_seed=0)
    table = write_table_file(c, tmp_path / "t.evtab")
    lines = "\n".join(" ".join(f"{v:.3f}" for v in row) for row in traj["sensors"][0, :20]) + "\n"
    r = subprocess.run([controller_binary, "loop", "--table", str(table), "--seed", "4"], input=lines, capture_output=True, text=True)
    assert r.returncode == 0
    motors = np.array([[float(x) for x in line.split()] for line in r.stdout.splitlines()])
    assert motors.shape == (20, 2) and np.abs(motors).max() <= 1000
    # the same steps through the Python binding
    py = load_table_file(table, run_seed=4)
    expected = np.array([py.step(row)[0] for row in np.float32([[float(v) for v in ln.split()] for ln in lines.splitlines()])])
    np.testing.assert_allclose(motors, expected, rtol=0, atol=1e-3)
    bad = subprocess.run([controller_binary, "loop", "--table", str(table), "--seed", "4"], input="1 2 3\n", capture_output=True, text=True)
    assert bad.returncode == 2 and "stdin line 1: expected 8 IR values, got 3" in bad.stderr
    nan = subprocess.run([controller_binary, "loop", "--table", str(table), "--seed", "4"], input="1 2 3 4 5 6 7 nan\n",
                         capture_output=True, text=True)
    assert nan.returncode == 2 and "not a finite number" in nan.stderr


def test_binary_refuses_a_bad_table_with_its_reason(tmp_path, controller_binary):
    f = tmp_path / "bad.evtab"
    f.write_bytes(b"NOTATABLE" + bytes(100))
    r = subprocess.run([controller_binary, "loop", "--table", str(f), "--seed", "0"], input="", capture_output=True, text=True)
    assert r.returncode == 2 and "table refused: table_bad_magic" in r.stderr
    with pytest.raises(ValueError, match="bad.evtab"):
        load_table_file(f, run_seed=0)


def test_bad_params_are_refused():
    with pytest.raises(ValueError, match="alpha"):
        Phase2Params(alpha=1.5)
    with pytest.raises(ValueError, match="lam"):
        Phase2Params(lam=0)
