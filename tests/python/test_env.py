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
