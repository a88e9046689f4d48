"""The gymnasium environment evite/EPuck-v0."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import evite  # noqa: F401  (registers the environment)
from evite.env import EPuckEnv


def test_env_passes_gymnasium_checker():
    env = gym.make("evite/EPuck-v0", arena="maze", max_steps=50, render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)


def test_reward_counts_new_squares_and_info_reports_coverage():
    env = EPuckEnv(arena="easy", max_steps=100)
    obs, info = env.reset(seed=3)
    assert obs.shape == (8,) and obs.dtype == np.float32
    p1_start = info["p1"]
    total = 0.0
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(np.array([1.0, 1.0], np.float32))
        assert reward >= 0
        total += reward
    assert truncated and not terminated
    assert info["p1"] == p1_start + total
    assert info["p1"] > p1_start


def test_same_seed_same_episode():
    def run(seed):
        env = EPuckEnv(arena="graph", max_steps=60)
        env.reset(seed=seed)
        return [env.step(np.array([0.8, 0.5]))[0] for _ in range(60)]

    np.testing.assert_array_equal(run(9), run(9))
    assert not np.array_equal(run(9), run(10))


def test_render_gives_an_rgb_image():
    env = EPuckEnv(arena="easy", render_mode="rgb_array", max_steps=5)
    env.reset(seed=0)
    env.step(np.zeros(2))
    img = env.render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8


def test_bad_action_and_options_are_refused():
    env = EPuckEnv(arena="easy")
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="render_mode"):
        EPuckEnv(render_mode="human")


@pytest.mark.slow
def test_render_leaves_matplotlibs_backend_and_figures_alone():
    import subprocess
    import sys

    # a fresh interpreter whose backend is not Agg: render must not switch it or open a pyplot figure
    code = (
        "import matplotlib; matplotlib.use('svg'); import matplotlib.pyplot as plt\n"
        "import numpy as np; from evite.env import EPuckEnv\n"
        "env = EPuckEnv(arena='easy', render_mode='rgb_array', max_steps=5); env.reset(seed=0); env.step(np.zeros(2))\n"
        "img = env.render(); print(matplotlib.get_backend(), len(plt.get_fignums()), img.shape)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.split(maxsplit=2) == ["svg", "0", "(240, 240, 3)\n"]


def _red_centroid(img: np.ndarray) -> tuple[float, float]:
    """The centre, in pixels, of the picture's red disk and arrow."""
    r, g, b = (img[..., k].astype(int) for k in range(3))
    red = (r > 180) & (g < 140) & (b < 140)
    ys, xs = np.nonzero(red)
    return xs.mean(), ys.mean()


def test_render_draws_the_robot_where_it_is_not_at_the_start():
    env = EPuckEnv(arena="field", render_mode="rgb_array", max_steps=400)
    env.reset(seed=1)
    at_start = _red_centroid(env.render())
    for _ in range(150):
        env.step(np.array([1.0, 1.0], np.float32))
    moved = env.unwrapped._world.pose(0)
    start = env.arena.start
    assert np.hypot(moved.x - start.x, moved.y - start.y) > 0.05  # the robot did go somewhere
    now = _red_centroid(env.render())
    # the red disk moved with the robot, by the robot's displacement (same sign on x; y grows downward in pixels)
    dx, dy = now[0] - at_start[0], now[1] - at_start[1]
    assert np.hypot(dx, dy) > 5
    assert np.sign(dx) == np.sign(moved.x - start.x) or abs(moved.x - start.x) < 0.01
    assert np.sign(-dy) == np.sign(moved.y - start.y) or abs(moved.y - start.y) < 0.01


def test_spec_reports_the_truncation_step():
    env = gym.make("evite/EPuck-v0", arena="easy", max_steps=37)
    assert env.spec.max_episode_steps == 37
    env.reset(seed=0)
    steps = 0
    truncated = False
    while not truncated:
        *_, truncated, _ = env.step(np.zeros(2, np.float32))
        steps += 1
    assert steps == 37


@pytest.mark.parametrize("bad", [[np.inf, 0.0], [0.0, -np.inf], [np.nan, 0.5]])
def test_a_non_finite_action_is_refused(bad):
    env = EPuckEnv(arena="easy")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be finite"):
        env.step(np.array(bad, np.float32))
