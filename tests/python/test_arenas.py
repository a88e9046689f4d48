"""Arena files: every shipped arena loads and its free space is connected; bad files are refused."""

import numpy as np
import pytest

from evite import _core, arenas


@pytest.mark.parametrize("name", [p.stem for p in arenas.shipped()])
def test_shipped_arena_free_space_is_connected_from_the_start(name):
    c = arenas.check(name)
    assert c.robot_space_connected, f"{name}: {c.unreachable_fraction:.1%} of the free space is unreachable"
    assert c.unreachable_fraction == 0.0


@pytest.mark.parametrize("name", ["graph", "maze"])
def test_designed_arenas_have_passages_of_at_least_10_cm(name):
    assert arenas.check(name).narrowest_passage >= 0.10


def test_connectivity_check_finds_a_closed_room():
    # a room walled off from the start: its free space is not reachable
    text = (
        "evite-arena 1\nname shut\nunits m\nbounds 0 0 0.6 0.6\nstart 0.1 0.1 0\nbox 0 0 0.6 0.6\n"
        "wall 0.3 0 0.3 0.6\n"
    )
    fs = arenas.free_space(_core.parse_arena(text, "shut.arena"))
    assert not fs.connected
    assert 0.4 < fs.unreachable_fraction < 0.6


def test_narrowest_passage_measures_a_doorway():
    # one doorway of 0.09 m in a dividing wall
    text = (
        "evite-arena 1\nname door\nunits m\nbounds 0 0 0.6 0.6\nstart 0.1 0.1 0\nbox 0 0 0.6 0.6\n"
        "wall 0.3 0 0.3 0.25\nwall 0.3 0.34 0.3 0.6\n"
    )
    w = arenas.narrowest_passage(_core.parse_arena(text, "door.arena"))
    assert w == pytest.approx(0.09, abs=0.005)


def test_easy_is_the_scaled_hard_maze():
    a = arenas.load("easy")
    assert a.bounds == (0.0, 0.0, 0.6, 0.6)
    s = 0.6 / 195
    assert a.start.x == pytest.approx(31 * s, abs=1e-5)
    assert a.start.y == pytest.approx(16 * s, abs=1e-5)
    assert len(a.walls) == 11


@pytest.mark.parametrize(
    "body, fragment",
    [
        ("name t\nunits m\nbounds 0 0 1 1\nstart .5 .5 0\nbox 0 0 1 1\n", "must start with 'evite-arena"),
        ("evite-arena 7\n", "unknown format version 7"),
        ("evite-arena 1\nunits m\nbounds 0 0 1 1\nstart .5 .5 0\nbox 0 0 1 1\n", "key 'name': missing key"),
        ("evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nstart .5 .5 0\nbox 0 0 1 1\nwall 0 0 2 0\n", "bad.arena:7: key 'wall': wall point outside"),
        ("evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nstart 0.5 0.5 0\nbox 0 0 1 1\nwall 0.5 0 0.5 1\n", "start inside a wall"),
        ("evite-arena 1\nname t\nunits m\nbounds 0 0 1 x\n", "bad.arena:4: key 'bounds': 'x' is not a finite number"),
    ],
)
def test_bad_arena_file_is_refused_with_file_line_and_key(tmp_path, body, fragment):
    f = tmp_path / "bad.arena"
    f.write_text(body)
    with pytest.raises(ValueError, match=None) as e:
        arenas.load(f)
    assert str(f) in str(e.value)
    assert fragment in str(e.value)
    assert isinstance(e.value, _core.ArenaError)


def test_unknown_arena_name_is_refused():
    with pytest.raises(FileNotFoundError, match="unknown arena 'nowhere'"):
        arenas.arena_path("nowhere")


def test_render_writes_a_png(tmp_path):
    out = arenas.render("maze", tmp_path / "maze.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_distance_field_matches_the_cpp_distance():
    a = arenas.load("graph")
    xs = np.linspace(0.01, 0.59, 7)
    ys = np.linspace(0.02, 0.58, 5)
    d = arenas.distance_field(a, xs, ys)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            assert d[i, j] == pytest.approx(a.distance_to_walls(x, y), abs=1e-12)


def _text(walls: str, bounds: str = "0 0 0.6 0.6", start: str = "0.1 0.1 0") -> str:
    return f"evite-arena 1\nname t\nunits m\nbounds {bounds}\nstart {start}\n{walls}"


def test_an_arena_that_is_not_closed_fails_the_check_with_the_reason(tmp_path):
    f = tmp_path / "open.arena"
    f.write_text(_text("wall 0.3 0.1 0.3 0.5\n"))
    c = arenas.check(f)
    assert c.robot_space_connected  # connected, yet the robot can drive out of the bounds
    assert not c.closed and not c.ok
    assert "not closed" in c.reason


def test_a_gap_narrower_than_the_robot_keeps_the_arena_closed():
    # the box's right side has a 0.06 m gap: narrower than the 0.074 m e-puck, so it stays in
    a = _core.parse_arena(_text("polyline 0.6 0.33 0.6 0.6 0 0.6 0 0 0.6 0 0.6 0.27\n"), "gap.arena")
    assert not arenas.leaks(a)
    wide = _core.parse_arena(_text("polyline 0.6 0.35 0.6 0.6 0 0.6 0 0 0.6 0 0.6 0.25\n"), "gap.arena")
    assert arenas.leaks(wide)


def _brute_force_distance(arena, xs, ys):
    # every wall against every cell, in NumPy: the oracle of the C++ field
    px, py = np.meshgrid(xs, ys)
    best = np.full(px.shape, np.inf)
    for x1, y1, x2, y2 in arena.walls:
        dx, dy = x2 - x1, y2 - y1
        len2 = dx * dx + dy * dy
        t = np.clip(((px - x1) * dx + (py - y1) * dy) / len2, 0.0, 1.0) if len2 > 0 else 0.0
        best = np.minimum(best, np.hypot(x1 + t * dx - px, y1 + t * dy - py))
    return best


@pytest.mark.parametrize("cap", [0.04, 0.08, np.inf])
def test_distance_field_matches_every_wall_against_every_cell_below_its_cap(cap):
    a = arenas.load("graph")
    xs, ys = np.arange(0.001, 0.6, 0.007), np.arange(0.001, 0.6, 0.011)
    got = arenas.distance_field(a, xs, ys, cap=cap)
    want = np.minimum(_brute_force_distance(a, xs, ys), cap)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_check_measures_the_narrowest_passage_only_when_read(monkeypatch):
    calls = []
    real = arenas.narrowest_passage
    monkeypatch.setattr(arenas, "narrowest_passage", lambda *a, **k: calls.append(1) or real(*a, **k))
    c = arenas.check("maze")
    assert c.ok and calls == []
    assert c.narrowest_passage == pytest.approx(real(arenas.load("maze")))
    assert calls == [1]


def test_a_directory_is_refused_as_a_directory(tmp_path):
    with pytest.raises(ValueError, match=f"{tmp_path}: is a directory, not an arena file"):
        arenas.load(tmp_path)


@pytest.mark.parametrize(
    "body, fragment",
    [
        ("evite-arena 1\nname t\nunits m\nbounds 0 0 1e6 1e6\n", "bad.arena:4: key 'bounds': 1e+06 is beyond the limit"),
        ("evite-arena 1\nname t\nunits m\nbounds -1e300 0 1e300 1\n", "bad.arena:4: key 'bounds': -1e+300 is beyond"),
        ("evite-arena 1\nname t\nunits m\nbounds 0 0 20 20\n", "at most 10 m on a side"),
        ("evite-arena 1\n\xff\xfe garbage", "bad.arena: not an arena file: byte 0xff at offset 14"),
        (_text("box 0 0 0.6 0.6\n" + "wall 0.5 0.1 0.5 0.5\n" * 6400), "walls whose boxes overlap in 20476804 pairs"),
    ],
)
def test_arenas_beyond_the_limits_or_not_text_are_refused_naming_file_and_key(tmp_path, body, fragment):
    f = tmp_path / "bad.arena"
    f.write_bytes(body.encode("latin-1"))
    with pytest.raises(_core.ArenaError) as e:
        arenas.load(f)
    assert fragment in str(e.value)
