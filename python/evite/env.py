"""A gymnasium environment of one e-puck in an arena: ``evite/EPuck-v0``.

Observation: the 8 raw IR values, ``Box(0, 4095, (8,), float32)``.
Action: ``Box(-1, 1, (2,), float32)``, scaled to ±1000 steps/s per wheel.
Reward: squares of the coverage grid newly visited this step (first visits of the episode).
``info``: p1, p2, collisions (steps in contact this episode), pose.
An episode truncates after ``max_steps`` steps, which ``spec.max_episode_steps`` reports.
``render()`` draws on its own Figure; matplotlib's global state is never touched.
"""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from evite import _core, arenas
from evite.params import Config

#: the tree's defaults: an episode is one epoch of the robot of sim in phase 1's arena
_DEFAULTS = Config()


class EPuckEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 31}

    def __init__(self, *, arena: str = _DEFAULTS.phase1.arena, max_steps: int = _DEFAULTS.sim.steps,
                 motor_noise: float = _DEFAULTS.sim.motor_noise, ir_noise_scale: float = _DEFAULTS.sim.ir_noise_scale,
                 render_mode: str | None = None):
        self._spec = None
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        if max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {max_steps}")
        self.arena = arenas.load(arena)
        self.max_steps = max_steps
        self.motor_noise = motor_noise
        self.ir_noise_scale = ir_noise_scale
        self.render_mode = render_mode
        self.observation_space = spaces.Box(0.0, 4095.0, shape=(8,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._world = None
        self._cov = None
        self._t = 0
        self._collisions0 = 0
        self._path: list[tuple[float, float]] = []

    @property
    def spec(self):
        """The environment's EnvSpec (set by gymnasium.make), its max_episode_steps the truncation at ``max_steps``."""
        return self._spec

    @spec.setter
    def spec(self, value) -> None:
        self._spec = None if value is None else dataclasses.replace(value, max_episode_steps=self.max_steps)

    def _obs(self) -> np.ndarray:
        return self._world.sense(0).astype(np.float32)

    def _info(self) -> dict:
        p = self._world.pose(0)
        return {"p1": self._cov.p1, "p2": self._cov.p2, "collisions": int(self._world.collisions(0) - self._collisions0),
                "pose": (p.x, p.y, p.theta)}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        # the world's own generator is seeded from the environment's
        world_seed = int(self.np_random.integers(0, 2**63 - 1))
        self._world = _core.World(self.arena, seed=world_seed, motor_noise=self.motor_noise, ir_noise_scale=self.ir_noise_scale)
        self._world.add_robot()
        self._cov = _core.Coverage(self.arena)
        s = self.arena.start
        self._cov.begin_epoch(s.x, s.y)
        self._t = 0
        self._collisions0 = 0
        self._path = [(s.x, s.y)]
        return self._obs(), self._info()

    def step(self, action):
        if self._world is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (2,):
            raise ValueError(f"action must have shape (2,), got {np.shape(action)}")
        if not np.isfinite(a).all():
            raise ValueError(f"action must be finite, in [-1, 1] per wheel, got {a.tolist()}")
        a = np.clip(a, -1.0, 1.0) * _core.MAX_SPEED
        before = self._cov.p1
        self._world.set_wheels(0, float(a[0]), float(a[1]))
        self._world.step()
        p = self._world.pose(0)
        self._cov.update(p.x, p.y)
        self._path.append((p.x, p.y))
        self._t += 1
        reward = float(self._cov.p1 - before)
        truncated = self._t >= self.max_steps
        return self._obs(), reward, False, truncated, self._info()

    def render(self):
        """The arena, the path so far and the robot at its pose, as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array" or self._world is None:
            return None
        from matplotlib.backends.backend_agg import FigureCanvasAgg  # imported here: matplotlib takes most of a second
        from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

        fig = Figure(figsize=(3, 3), dpi=80)
        canvas = FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        p = self._world.pose(0)
        arenas.draw(ax, self.arena, grid=False, robot=_core.Pose(p.x, p.y, p.theta))
        path = np.array(self._path)
        ax.plot(path[:, 0], path[:, 1], lw=0.8, color="tab:blue")
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def register() -> None:
    """Registers ``evite/EPuck-v0`` with gymnasium (done when ``evite.env`` is imported, so that
    ``gym.make("evite.env:evite/EPuck-v0")`` finds it; ``import evite`` alone does not import gymnasium)."""
    if "evite/EPuck-v0" not in gym.registry:
        gym.register(id="evite/EPuck-v0", entry_point="evite.env:EPuckEnv")


register()
