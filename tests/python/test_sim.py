"""The simulator through Python: batch runner, per-step API, coverage and determinism."""

import hashlib

import numpy as np
import pytest

from evite import _core, arenas
from evite.params import Config


def test_batch_runner_returns_arrays_of_the_promised_shapes():
    a = arenas.load("easy")
    r = _core.simulate(a, _core.BraitenbergController(), epochs=2, steps=300, seed=3, record=True)
    assert r["p1"].shape == (2,) and r["p2"].shape == (2,) and r["collisions"].shape == (2,)
    assert r["sensors"].shape == (2, 300, 8) and r["sensors"].dtype == np.float32
    assert r["motors"].shape == (2, 300, 2)
    assert r["poses"].shape == (2, 300, 3)
    assert r["cumulative"].shape == (100, 100)
    assert (r["p2"] <= r["p1"]).all() and (r["p1"] > 0).all()
    assert np.all((r["sensors"] >= 0) & (r["sensors"] <= 4095))
    assert np.all(np.abs(r["motors"]) <= 1000)


def test_batch_runner_equals_the_per_step_api_for_the_same_seed():
    a = arenas.load("maze")
    batch = _core.simulate(a, _core.BraitenbergController(), epochs=1, steps=500, seed=11, record=True)
    world = _core.World(a, seed=11)
    world.add_robot()
    cov = _core.Coverage(a)
    ctrl = _core.BraitenbergController()
    cov.begin_epoch(a.start.x, a.start.y)
    poses = []
    for t in range(500):
        ir = world.sense(0)
        np.testing.assert_array_equal(ir, batch["sensors"][0, t])
        wheels = ctrl.act(ir)
        world.set_wheels(0, float(wheels[0]), float(wheels[1]))
        world.step()
        p = world.pose(0)
        cov.update(p.x, p.y)
        poses.append((p.x, p.y, p.theta))
    np.testing.assert_array_equal(np.float32(poses), batch["poses"][0])
    assert cov.p1 == batch["p1"][0] and cov.p2 == batch["p2"][0]
    np.testing.assert_array_equal(cov.cumulative_visits, batch["cumulative"])


def test_same_seed_same_trajectory_other_seed_another():
    a = arenas.load("graph")

    def digest(seed):
        r = _core.simulate(a, _core.BraitenbergController(), epochs=2, steps=1000, seed=seed, record=True)
        return hashlib.sha256(r["poses"].tobytes() + r["sensors"].tobytes()).hexdigest()

    assert digest(5) == digest(5)
    assert digest(5) != digest(6)


def test_cumulative_map_sums_the_epoch_visits():
    a = arenas.load("easy")
    r = _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=400, seed=2)
    assert r["cumulative"].sum() >= r["p1"].sum() + r["p2"].sum()
    assert (r["cumulative"] > 0).sum() >= r["p1"].max()


def test_bad_batch_arguments_are_refused():
    a = arenas.load("easy")
    with pytest.raises(ValueError, match="epochs must be >= 0"):
        _core.simulate(a, _core.BraitenbergController(), epochs=-1, steps=10, seed=0)
    with pytest.raises(ValueError, match="shape"):
        _core.BraitenbergController().act(np.zeros(5, np.float32))
    w = _core.World(a, seed=0)
    with pytest.raises(IndexError):
        w.sense(0)
    with pytest.raises(ValueError, match="motor_noise"):
        _core.World(a, seed=0, motor_noise=-1)


def test_robots_collide_and_see_each_other():
    a = arenas.load("maze")
    w = _core.World(a, seed=0, motor_noise=0.0)
    w.add_robot(_core.Pose(0.07, 0.07, 0.0))
    w.add_robot(_core.Pose(0.07 + 0.074 + 0.03, 0.07, np.pi))
    assert w.ray_distances(0)[0] < 0.07
    for _ in range(60):  # drive head-on
        w.set_wheels(0, 500, 500)
        w.set_wheels(1, 500, 500)
        w.step()
    d = np.hypot(w.pose(0).x - w.pose(1).x, w.pose(0).y - w.pose(1).y)
    assert d > 2 * _core.BODY_RADIUS - 0.005
    assert w.collisions(0) > 0 and w.collisions(1) > 0


def test_scatter_poses_places_robots_apart_and_clear_of_walls():
    a = arenas.load("easy")
    poses = _core.scatter_poses(a, 12, seed=4)
    assert len(poses) == 12
    for i, p in enumerate(poses):
        assert a.distance_to_walls(p.x, p.y) >= _core.BODY_RADIUS
        for q in poses[:i]:
            assert np.hypot(p.x - q.x, p.y - q.y) >= 2 * _core.BODY_RADIUS


def test_snapshot_is_the_cumulative_map_after_k_epochs():
    a = arenas.load("graph")
    long = _core.simulate(a, _core.BraitenbergController(), epochs=4, steps=300, seed=8, snapshot_epoch=2)
    short = _core.simulate(a, _core.BraitenbergController(), epochs=2, steps=300, seed=8)
    np.testing.assert_array_equal(long["cumulative_snapshot"], short["cumulative"])
    assert long["cumulative"].sum() > short["cumulative"].sum()
    assert long["modes"].shape == (4, 3) and not long["modes"].any()  # Braitenberg has no modes


def test_box2d_calls_the_modules_clock():
    # the Python module's own symbol lookup, not an executable's: Box2D's Step must read
    # the replacement clock (0 ms) in the default build, its own (> 0 ms) otherwise
    ms = _core.box2d_profile_probe_ms()
    assert (ms == 0.0) if _core.box2d_clock_is_off() else (ms > 0.0)


def test_random_actions_are_uniform_seeded_and_held_for_hold_steps():
    from evite import sim

    ir = np.zeros(8, np.float32)
    a = sim.RandomController(seed=5, hold=3)
    draws = np.array([a.act(ir) for _ in range(3000)])
    assert (np.abs(draws) <= 1000).all()
    # each draw is held for exactly three steps, then a new one comes
    assert (draws[0::3] == draws[1::3]).all() and (draws[0::3] == draws[2::3]).all()
    assert (draws[0::3][1:] != draws[0::3][:-1]).all()
    # uniform: the mean of 1000 draws within 4 standard errors of 0, the quartiles near +-500
    fresh = draws[0::3]
    assert np.abs(fresh.mean(axis=0)).max() < 4 * 577 / np.sqrt(len(fresh))
    assert np.allclose(np.percentile(fresh, [25, 75], axis=0), [[-500, -500], [500, 500]], atol=80)
    b = sim.RandomController(seed=5, hold=3)
    assert (np.array([b.act(ir) for _ in range(3000)]) == draws).all()
    with pytest.raises(ValueError, match="hold must be >= 1"):
        sim.RandomController(seed=1, hold=0)


def test_simulate_returns_centre_and_run_coverage():
    from evite import arenas

    arena = arenas.load("easy")
    r = _core.simulate(arena, _core.BraitenbergController(), epochs=3, steps=300, seed=4, record=True)
    for k in ("p1_centre", "p2_centre", "p1_run", "p2_run"):
        assert r[k].shape == (3,)
    # the run counts only grow and bound the epochs' counts; they read the cumulative map at the end
    assert (np.diff(r["p1_run"]) >= 0).all() and (r["p1_run"] >= r["p1"]).all() and (r["p2_run"] <= r["p1_run"]).all()
    assert r["p1_run"][-1] == (r["cumulative"] >= 1).sum() and r["p2_run"][-1] == (r["cumulative"] >= 2).sum()
    # the centre's squares, recounted from the recorded poses (an epoch starts at the arena's start pose)
    x0, y0, _, _ = arena.bounds
    cell = arena.square_side / arena.grid
    for e in range(3):
        xs = np.r_[arena.start.x, r["poses"][e, :, 0].astype(float)]
        ys = np.r_[arena.start.y, r["poses"][e, :, 1].astype(float)]
        sq = np.floor((ys - y0) / cell).astype(int) * arena.grid + np.floor((xs - x0) / cell).astype(int)
        entries = sq[np.r_[True, sq[1:] != sq[:-1]]]
        counts = np.bincount(entries)
        assert r["p1_centre"][e] == (counts >= 1).sum() and r["p2_centre"][e] == (counts >= 2).sum()


def test_simulate_counts_the_run_by_epochs_and_by_the_centre():
    from evite import arenas

    arena = arenas.load("easy")
    r = _core.simulate(arena, _core.BraitenbergController(), epochs=4, steps=250, seed=9, record=True)
    # squares covered in two epochs or more: none after the first, never more than those covered twice
    assert r["p2_run_epochs"][0] == 0 and (np.diff(r["p2_run_epochs"]) >= 0).all()
    assert (r["p2_run_epochs"] <= r["p2_run"]).all() and r["p2_run_epochs"][-1] > 0
    # the centre's run counts are the per-epoch centre squares pooled over the epochs
    x0, y0, _, _ = arena.bounds
    cell = arena.square_side / arena.grid
    entries = []
    for e in range(4):
        xs = np.r_[arena.start.x, r["poses"][e, :, 0].astype(float)]
        ys = np.r_[arena.start.y, r["poses"][e, :, 1].astype(float)]
        sq = np.floor((ys - y0) / cell).astype(int) * arena.grid + np.floor((xs - x0) / cell).astype(int)
        entries.append(sq[np.r_[True, sq[1:] != sq[:-1]]])
        counts = np.bincount(np.concatenate(entries))
        assert r["p1_run_centre"][e] == (counts >= 1).sum() and r["p2_run_centre"][e] == (counts >= 2).sum()


def test_simulate_reports_how_the_robot_moved_from_its_recorded_poses():
    from evite import arenas

    arena = arenas.load("easy")
    steps = 250
    r = _core.simulate(arena, _core.BraitenbergController(), epochs=2, steps=steps, seed=2, record=True)
    for e in range(2):
        xy = np.r_[[[arena.start.x, arena.start.y]], r["poses"][e, :, :2].astype(float)]
        path = np.linalg.norm(np.diff(xy, axis=0), axis=1).sum()
        assert r["path_m"][e] == pytest.approx(path, rel=1e-4)
        windows = xy[::100]  # the start, then every 100th step: two whole windows in 250 steps
        net = np.linalg.norm(np.diff(windows, axis=0), axis=1).mean()
        assert r["net_m"][e] == pytest.approx(net, rel=1e-4, abs=1e-6)
        # a step sees no wall when every ray reaches the IR range
        free = (r["rays"][e] >= np.float32(_core.IR_RANGE)).all(axis=1).sum()
        assert r["free_steps"][e] == free
    # a controller without clusters records no decisions
    assert (r["decision_steps"] == -1).all() and "decisions" not in r


def test_simulate_with_the_evite_controller_tallies_the_decisions_it_records():
    from evite import arenas

    rng = np.random.default_rng(0)
    sensors = rng.uniform(0, 4095, (6, 8)).astype(np.float32)
    motors = np.array([[500, 500], [-500, 500], [500, -500]], np.float32)
    c = _core.Controller(sensors, motors, motors - 50, motors + 50, lam=5, mu=5, seed=3)
    r = _core.simulate(arenas.load("easy"), c, epochs=3, steps=200, seed=1, record=True)
    d = r["decision_steps"]
    assert d.shape == (3, 200, 3) and (d[..., 1] >= 0).all() and (d[..., 2] >= 0).all()
    tally = np.zeros((6, 3), np.int64)
    np.add.at(tally, (d[..., 1].ravel(), d[..., 2].ravel()), 1)
    assert (r["decisions"] == tally).all() and r["decisions"].sum() == 600
    # the recorded modes are those counted per epoch
    for m in range(3):
        assert ((d[..., 0] == m).sum(axis=1) == r["modes"][:, m]).all()
    # a score only where the mode was curious
    assert (r["scores"][d[..., 0] != 1] == 0).all()


# every World method that takes a robot index, with the other arguments it needs
_ROBOT_ACCESSORS = {
    "reset_robot": lambda w, r: w.reset_robot(r, _core.Pose(0.3, 0.3, 0.0)),
    "set_wheels": lambda w, r: w.set_wheels(r, 100.0, 100.0),
    "sense": lambda w, r: w.sense(r),
    "ray_distances": lambda w, r: w.ray_distances(r),
    "pose": lambda w, r: w.pose(r),
    "in_contact": lambda w, r: w.in_contact(r),
    "collisions": lambda w, r: w.collisions(r),
}


def test_the_accessor_list_covers_every_robot_method_of_world():
    import inspect

    takes_robot = {name for name, f in inspect.getmembers(_core.World) if not name.startswith("_")
                   and "robot:" in (getattr(f, "__doc__", "") or "") and name != "add_robot"}
    assert takes_robot == set(_ROBOT_ACCESSORS)


@pytest.mark.parametrize("name", sorted(_ROBOT_ACCESSORS))
@pytest.mark.parametrize("robots", [0, 2])
def test_every_robot_accessor_refuses_an_index_out_of_range(name, robots):
    w = _core.World(arenas.load("easy"), seed=1)
    for k in range(robots):
        w.add_robot(_core.Pose(0.1 + 0.2 * k, 0.05, 0.0) if k else arenas.load("easy").start)
    for bad in (-1, robots, robots + 1000):
        with pytest.raises(IndexError, match=f"robot index {bad} not in \\[0, {robots}\\)"):
            _ROBOT_ACCESSORS[name](w, bad)
    for good in range(robots):
        _ROBOT_ACCESSORS[name](w, good)


def test_record_from_keeps_the_last_epochs_of_the_same_run():
    from evite import arenas

    a = arenas.load("easy")
    whole = _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=150, seed=5, record=True)
    tail = _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=150, seed=5, record=True, record_from=2)
    assert tail["poses"].shape == (1, 150, 3) and tail["so_far"].shape == (1, 150, 3)
    for k in ("sensors", "motors", "poses", "rays", "decision_steps", "scores", "so_far"):
        assert (tail[k][0] == whole[k][2]).all(), k
    assert (tail["p1"] == whole["p1"]).all() and (tail["collisions"] == whole["collisions"]).all()
    with pytest.raises(ValueError, match="record_from must be in"):
        _core.simulate(a, _core.BraitenbergController(), epochs=3, steps=10, seed=5, record=True, record_from=4)


def test_the_counts_so_far_end_at_each_epochs_p1_p2_and_collisions():
    from evite import arenas

    r = _core.simulate(arenas.load("maze"), _core.RandomController(seed=2, hold=20), epochs=3, steps=1000, seed=8,
                       record=True)
    last = r["so_far"][:, -1]
    assert (last[:, 0] == r["p1"]).all() and (last[:, 1] == r["p2"]).all() and (last[:, 2] == r["collisions"]).all()
    assert (np.diff(r["so_far"], axis=1) >= 0).all()
    assert (r["collisions"] > 0).all()  # the checks above are not only of zeros


def test_the_recorded_q_and_stay_rows_are_the_controllers_rows_of_the_state_it_chose_in():
    from evite import arenas

    a = arenas.load("easy")
    # sensor centres from readings the robot meets near walls and away from them, so that its state changes
    seen = _core.simulate(a, _core.BraitenbergController(), epochs=1, steps=600, seed=1, record=True)["sensors"][0]
    sensors = seen[np.argsort(seen.max(axis=1))[::120]].copy()
    motors = np.array([[600, 600], [-400, 400], [400, -400], [200, 700]], np.float32)

    def controller():
        return _core.Controller(sensors, motors, motors - 50, motors + 50, lam=6, mu=4, seed=7)

    steps = 150
    r = _core.simulate(a, controller(), epochs=1, steps=steps, seed=3, record=True)
    q, stay, state = r["q_rows"][0], r["stay_rows"][0], r["decision_steps"][0, :, 1]
    assert q.shape == (steps, 4) and stay.shape == (steps, 4)
    assert q.max() > 0 and stay.max() > 0  # the windows fill
    # the oracle: the same run stopped right after step t (the first t + 1 steps of an epoch do not depend on its
    # length); its tables' row of step t's state is what the choice saw, as no window changes after a choice
    for t in (0, 1, 17, 64, 111, steps - 1):
        c = controller()
        _core.simulate(a, c, epochs=1, steps=t + 1, seed=3)
        assert (c.q_matrix()[state[t]] == q[t]).all(), t
        assert (c.stay_matrix()[state[t]] == stay[t]).all(), t
    # a controller without clusters records no rows
    assert "q_rows" not in _core.simulate(a, _core.BraitenbergController(), epochs=1, steps=5, seed=3, record=True)


def test_the_control_step_is_a_world_option_that_scales_each_step_s_motion():
    from evite import arenas

    arena = arenas.load("field")
    moved = {}
    for dt in (0.032, 0.064):
        w = _core.World(arena, seed=1, motor_noise=0.0, time_step=dt)
        w.add_robot(_core.Pose(1.0, 1.2, 0.0))
        for _ in range(10):
            w.set_wheels(0, 800, 800)
            w.step()
        moved[dt] = w.pose(0).x - 1.0
    assert moved[0.032] == pytest.approx(10 * 0.8 * 2 * np.pi * 0.0205 * 0.032, rel=1e-4)
    assert moved[0.064] == pytest.approx(2 * moved[0.032], rel=1e-4)
    # the batch runner and phase 1's rollouts take it as the other world options
    r = _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=100, seed=3, time_step=0.064)
    q = _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=100, seed=3, time_step=0.032)
    assert r["path_m"][0] == pytest.approx(2 * q["path_m"][0], rel=0.05)
    # a world not told its step takes the default one, the tree's
    d = _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=100, seed=3)
    assert d["path_m"][0] == _core.simulate(arena, _core.BraitenbergController(), epochs=1, steps=100, seed=3,
                                            time_step=Config().sim.time_step)["path_m"][0]
    with pytest.raises(ValueError, match="time_step"):
        _core.World(arena, seed=1, time_step=0.3)


def test_phase1_rollouts_take_the_control_step():
    from evite import arenas

    genome = np.random.default_rng(0).normal(0, 1, _core.GENOME_SIZE).astype(np.float32)[None, :]
    seeds = np.array([5], np.uint64)
    out = {dt: _core.rollout_genomes(arenas.load("easy"), genome, seeds, epochs=1, steps=50, time_step=dt)
           for dt in (0.032, 0.064)}
    a, b = (np.asarray(out[dt]["sensors"]) for dt in (0.032, 0.064))
    assert a.shape == b.shape and not np.array_equal(a, b)
