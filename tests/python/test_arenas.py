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
