"""The mechanism table: what the robot did, from hand-made run figures whose answers are known."""

import dataclasses
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from evite import _core
from evite.experiment import mechanism, report
from evite.experiment.mechanism import Motion


@pytest.mark.parametrize("space", ["raw", "distance", "log"])
@pytest.mark.parametrize("wall", [0.004, 0.012, 0.035, 0.065])
def test_nearest_wall_of_a_centre_is_the_distance_its_largest_reading_stands_for(space, wall):
    raw = np.full(8, _core.ir_lookup(0.07)[0], np.float32)
    raw[3] = _core.ir_lookup(wall)[0]
    centre = _core.sensor_transform(raw[None, :], space=space, ir_table="webots2022")[0]
    assert mechanism.nearest_wall_m(centre, space, "webots2022") == pytest.approx(wall, abs=2e-4)


def test_a_centre_that_sees_nothing_is_at_the_ir_range():
    raw = np.full(8, 60.0, np.float32)  # below the last row's value
    assert mechanism.nearest_wall_m(raw, "raw", "webots2022") == pytest.approx(_core.IR_RANGE)


def test_turning_radius_of_wheel_speeds():
    half_axle = _core.AXLE_LENGTH / 2
    assert mechanism.turning_radius_m(500, 500) == np.inf
    assert mechanism.turning_radius_m(-700, 700) == 0.0
    # one wheel still: the robot pivots on it, its centre half an axle away
    assert mechanism.turning_radius_m(0, 800) == pytest.approx(half_axle)
    # (965, 448): the right turn of about 7 cm radius
    assert mechanism.turning_radius_m(965, 448) == pytest.approx(half_axle * 1413 / 517)


def _motion(decisions=None, epochs=4):
    sensors = np.array([[67.0] * 8, [67.0] * 7 + [_core.ir_lookup(0.01)[0]]], np.float32)
    motors = np.array([[900.0, 300.0], [-500.0, 500.0], [600.0, 600.0]], np.float32)
    return Motion(path_m=np.full(epochs, 4.0), net_m=np.full(epochs, 0.05), free_steps=np.full(epochs, 500),
                  decisions=decisions, sensor_centres=sensors if decisions is not None else None,
                  motor_centres=motors if decisions is not None else None, sensor_space="raw", ir_table="webots2022")


def test_run_figures_of_a_hand_made_run():
    # 2 states x 3 actions: state 0 holds 750 of 1000 steps, action 0 600 of them
    d = np.array([[600, 100, 50], [10, 200, 40]], np.int64)
    f = mechanism.run_figures(_motion(d), np.array([100, 300, 800, 900]), steps=1000)
    assert f["top_state_share"] == pytest.approx(0.75)
    assert f["top_state_wall_cm"] == pytest.approx(7.0)  # state 0 sees nothing
    assert f["top_action_share"] == pytest.approx(0.8)
    assert (f["top_left"], f["top_right"]) == (900.0, 300.0)
    assert f["top_radius_cm"] == pytest.approx(100 * _core.AXLE_LENGTH / 2 * 1200 / 600)
    assert f["net_cm_per_100"] == pytest.approx(5.0)
    assert f["path_mm_per_step"] == pytest.approx(4.0)  # 4 m over 1000 steps per epoch
    assert f["free_share"] == pytest.approx(0.5)
    assert f["p1_run_1"] == 100 and f["p1_run_10"] != f["p1_run_10"]  # 4 epochs: nothing after 10


def test_a_run_without_decisions_has_movement_figures_only():
    f = mechanism.run_figures(_motion(None), np.array([5, 6, 7, 8]), steps=1000)
    assert np.isnan(f["top_state_share"]) and np.isnan(f["top_radius_cm"])
    assert f["net_cm_per_100"] == pytest.approx(5.0)


def test_rows_take_the_median_over_runs_and_the_table_marks_what_a_method_lacks():
    def result(method, run, d):
        return report.RunResult(arena="easy", method=method, run=run, p1=np.ones(4), p2=np.ones(4),
                                collisions=np.zeros(4), visits_early=np.zeros((2, 2)), visits_all=np.zeros((2, 2)),
                                n_s=2, n_a=3, measure="run", p1_run=np.array([1, 2, 3, 4]) * (run + 1), motion=_motion(d))

    runs = [result("im", k, np.array([[600 - 100 * k, 100, 50], [10, 200, 40]])) for k in range(3)]
    runs.append(result("braitenberg", 0, None))
    rows = mechanism.rows(runs, steps=1000)
    im, br = rows
    shares = sorted((600 - 100 * k + 150) / (1000 - 100 * k) for k in range(3))
    assert im["runs"] == 3 and im["top_state_share"] == pytest.approx(shares[1])
    assert im["p1_run_1"] == 2.0  # runs read 1, 2, 3 after one epoch
    assert np.isnan(br["top_state_share"])
    text = mechanism.markdown(rows, {r["method"]: report.method_label(r["method"]) for r in rows})
    line = next(l for l in text.splitlines() if l.startswith("| easy | Braitenberg |"))
    assert line.count("—") == 6 and "5.0" in line


# ---------------------------------------------------------------- one replayed epoch, step by step


def _epoch(states):
    """Steps along x, 1 cm each, from the origin; the state sequence given, action 2 in state 5, else 0."""
    n = len(states)
    states = np.array(states)
    decisions = np.stack([np.ones(n, int), states, np.where(states == 5, 2, 0)], axis=1)
    poses = np.stack([0.01 * np.arange(1, n + 1), np.zeros(n), np.zeros(n)], axis=1)
    rays = np.full((n, 8), 0.07)
    rays[states != 5, 3] = 0.005  # touching the wall in every state but 5
    collisions = np.cumsum(states != 5)  # each step outside state 5 ends in a collision
    so_far = np.stack([np.arange(n), np.zeros(n), collisions], axis=1)
    motors = np.where((states == 5)[:, None], [[900.0, 1000.0]], [[-900.0, 1000.0]])
    return SimpleNamespace(start=np.zeros(3), poses=poses, rays=rays, decisions=decisions, so_far=so_far,
                           motors=motors, p1=42, collisions=int(collisions[-1]))


def test_the_top_state_its_stays_and_what_the_robot_did_there():
    # state 5 three times: stays of 3, 1 and 2 steps (the last at the epoch's end); 4 steps elsewhere
    r = mechanism.epoch_loop(_epoch([5, 5, 5, 1, 5, 2, 1, 5, 5, 3]))
    assert (r["top_state"], r["stays"], r["median_stay"]) == (5, 3, 2.0)
    assert r["top_share"] == pytest.approx(0.6) and r["touching"] == pytest.approx(0.4)
    assert (r["top_action"], r["top_action_share"]) == (2, 1.0)
    assert r["wheels_there"] == [900.0, 1000.0]
    assert (r["collided_there"], r["collided_elsewhere"]) == (0.0, 1.0)
    assert r["path_m"] == pytest.approx(0.10) and r["farthest_m"] == pytest.approx(0.10)
    assert (r["p1"], r["collisions"]) == (42, 4)
    assert (r["babbling"], r["curious"], r["exploratory"]) == (0.0, 1.0, 0.0)


def test_a_controller_without_states_gets_the_motion_figures_alone():
    e = _epoch([5, 1, 1])
    e.decisions[:] = -1
    assert sorted(mechanism.epoch_loop(e)) == ["collisions", "farthest_m", "p1", "path_m", "touching"]


# ---------------------------------------------------------------- the cases at the edges


def test_a_log_centre_reads_the_wall_its_raw_reading_stands_for_and_a_space_is_compared_by_value():
    raw = np.full(8, _core.ir_lookup(0.07)[0], np.float32)
    raw[5] = _core.ir_lookup(0.02)[0]
    log = _core.sensor_transform(raw[None, :], space="log", ir_table="webots2022")[0]
    want = mechanism.nearest_wall_m(raw, "raw", "webots2022")
    assert want == pytest.approx(0.02, abs=2e-4)
    assert mechanism.nearest_wall_m(log, "log", "webots2022") == pytest.approx(want, abs=1e-6)
    # a space's name as a run file gives it back: a string of its own, not the literal's object
    raw_name = "".join(["r", "a", "w"])
    assert mechanism.nearest_wall_m(raw, raw_name, "webots2022") == want


def test_equal_wheel_speeds_of_distinct_objects_drive_a_straight_line():
    left, right = float(np.float32(300.0)), float(np.float32(300.0))
    assert left is not right
    assert mechanism.turning_radius_m(left, right) == np.inf


def test_run_figures_at_the_edges_of_the_decisions_and_of_the_early_epochs():
    # no step decided: no top state; one step decided: its state and action
    none = mechanism.run_figures(_motion(np.zeros((2, 3), np.int64)), np.arange(1, 5), steps=1000)
    assert np.isnan(none["top_state_share"]) and np.isnan(none["top_state_wall_cm"])
    one = mechanism.run_figures(_motion(np.array([[0, 0, 0], [0, 1, 0]])), np.arange(1, 5), steps=1000)
    assert one["top_state_share"] == 1.0 and one["top_state_wall_cm"] == pytest.approx(1.0, abs=0.02)
    assert (one["top_left"], one["top_right"]) == (-500.0, 500.0) and one["top_radius_cm"] == 0.0
    # a run of exactly 10 and of exactly 50 epochs reads the coverage after its last one
    p1_run = 10 * np.arange(1, 51)
    f = mechanism.run_figures(_motion(None, epochs=50), p1_run, steps=1000)
    assert (f["p1_run_1"], f["p1_run_10"], f["p1_run_50"]) == (10.0, 100.0, 500.0)
    f = mechanism.run_figures(_motion(None, epochs=10), p1_run[:10], steps=1000)
    assert f["p1_run_10"] == 100.0 and np.isnan(f["p1_run_50"])
    assert sorted(k for k in f if k.startswith("p1_run_")) == ["p1_run_1", "p1_run_10", "p1_run_50"]


def test_the_table_lists_every_row_after_the_early_epochs_and_names_the_runners_window():
    def result(method, run):
        return report.RunResult(arena="easy", method=method, run=run, p1=np.ones(12), p2=np.ones(12),
                                collisions=np.zeros(12), visits_early=np.zeros((2, 2)), visits_all=np.zeros((2, 2)),
                                n_s=2, n_a=3, measure="run", p1_run=np.arange(1, 13) * (run + 1),
                                motion=_motion(None, epochs=12))

    rows = mechanism.rows([result("im", 0), result("braitenberg", 0)], steps=1000)
    text = mechanism.markdown(rows, {"im": "IM", "braitenberg": "Braitenberg"})
    lines = text.splitlines()
    head = lines.index("| arena | method | after 1 epoch | after 10 epochs |")
    assert lines[head + 2:head + 4] == ["| easy | IM | 1 | 10 |", "| easy | Braitenberg | 1 | 10 |"]
    # the net displacement's window is the runner's (cpp/sim/runner.hpp)
    header = (Path(__file__).resolve().parents[2] / "cpp" / "sim" / "runner.hpp").read_text()
    window = int(re.search(r"kDisplacementWindow = (\d+);", header).group(1))
    assert mechanism.WINDOW_STEPS == window and f"where it stood {window} steps before" in text


def test_motion_figures_are_read_only():
    m = _motion(None)
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.path_m = np.zeros(4)


def test_an_epoch_that_starts_away_from_the_origin_in_state_0_touching_and_colliding():
    e = _epoch([0, 0, 0, 0, 7, 7, 3])
    e.start = np.array([0.5, -0.25, 1.0])
    e.poses[:, :2] += e.start[:2]
    e.rays[4:, :] = 0.07
    e.rays[4, 2] = mechanism.TOUCH_M  # a ray at exactly the touching distance is not closer than it
    e.decisions[:, 0] = [0, 0, 1, 2, 1, 1, 0]  # babbling, curious, exploratory
    r = mechanism.epoch_loop(e)
    assert r["top_state"] == 0 and r["top_share"] == pytest.approx(4 / 7) and r["stays"] == 1
    assert r["farthest_m"] == pytest.approx(0.07)
    assert r["touching"] == pytest.approx(4 / 7)  # the first four (ray 3 at 5 mm), not the fifth (at TOUCH_M)
    assert (r["babbling"], r["curious"], r["exploratory"]) == pytest.approx((3 / 7, 3 / 7, 1 / 7))
    # every step ends in a collision (no state is state 5 of _epoch), the first one too
    assert r["collided_there"] == 1.0 and r["collided_elsewhere"] == 1.0


def test_an_epoch_spent_in_one_state_has_no_collision_elsewhere():
    r = mechanism.epoch_loop(_epoch([5, 5, 5, 5]))
    assert r["top_share"] == 1.0 and r["collided_elsewhere"] == 0.0 and r["collided_there"] == 0.0


def test_the_top_state_is_told_from_the_states_above_it():
    r = mechanism.epoch_loop(_epoch([1, 1, 1, 4, 9, 1, 6]))
    assert r["top_state"] == 1 and r["top_share"] == pytest.approx(4 / 7) and r["stays"] == 2


def test_an_epoch_of_one_step():
    r = mechanism.epoch_loop(_epoch([5]))
    assert (r["top_state"], r["stays"], r["median_stay"], r["top_share"]) == (5, 1, 1.0, 1.0)
