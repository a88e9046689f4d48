"""Contact models through evite._core: a 45-degree push into a wall, and the options' checks."""

import math

import numpy as np
import pytest

from evite import _core
from evite.params import Config


def _box():
    return _core.parse_arena(
        "evite-arena 1\nname box\nunits m\nbounds 0 0 1 1\ngrid 100\nstart 0.5 0.5 0\n"
        "wall 0 0 1 0\nwall 1 0 1 1\nwall 1 1 0 1\nwall 0 1 0 0\n")


def _push(contact):
    w = _core.World(_box(), seed=0, motor_noise=0.0, contact=contact)
    w.add_robot(_core.Pose(0.3, 0.047, -math.pi / 4))
    xs = []
    for _ in range(150):
        w.set_wheels(0, 1000, 1000)
        w.step()
        xs.append(w.pose(0).x)
    return np.array(xs), w


def test_slide_slides_along_the_wall_and_grip_stops():
    slide, _ = _push("slide")
    grip, wg = _push("grip")
    assert slide[-1] - slide[20] > 0.1
    assert abs(grip[-1] - grip[20]) < 0.002 and wg.in_contact(0)


def test_contact_options_are_checked():
    with pytest.raises(ValueError, match="contact must be one of slide, grip, friction, got 'stick'"):
        _core.World(_box(), seed=0, contact="stick")
    with pytest.raises(ValueError, match=r"wall_friction must be >= 0, got -1.0"):
        _core.simulate(_box(), _core.BraitenbergController(), epochs=1, steps=1, seed=0, wall_friction=-1.0)
    with pytest.raises(ValueError, match="'sim.contact' must be one of slide, grip, friction"):
        Config().with_values({"sim.contact": "stick"})
    d = _core.defaults()
    assert d["world"]["contact"] == Config().sim.contact == "slide"
    assert d["world"]["wall_friction"] == Config().sim.wall_friction


def test_rollouts_take_the_contact_model():
    g = np.zeros((1, _core.GENOME_SIZE), np.float32)
    g[0, 90 + 10] = g[0, 101 + 10] = 1.0  # both output biases: straight ahead into the first wall
    a = _box()
    runs = {c: _core.rollout_genomes(a, g, np.array([1], np.uint64), steps=300, contact=c)["sensors"]
            for c in ("slide", "grip", "friction")}
    assert not np.array_equal(runs["slide"], runs["grip"]) and not np.array_equal(runs["slide"], runs["friction"])
