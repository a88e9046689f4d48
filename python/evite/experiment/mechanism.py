"""What a robot does in a run, beyond how much it covers: the mechanism behind a coverage number.

For every run the simulator counts how the robot moved (the length of its
path, its net displacement per 100-step window, the steps at which none of
its rays met a wall within the IR range), and for the EvITE controller (IM
and EvITE) how often it chose each action j in each sensor state i. From
these and the discretisation's centres come, per run:

- the share of steps in the most visited sensor state, and how near a wall
  that state's centre is;
- the share of that state's steps given to its most chosen action, the
  action's wheel speeds and the radius of the circle they drive;
- the net displacement per 100 steps and the path per step: a robot that
  sweeps the arena moves away from where it was, one that circles does not;
- the share of steps that see no wall;
- the run's cumulative coverage after its first epochs (how a prior helps).

The table gives the median of each over the runs of an (arena, method)
(docs/experiment.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evite import _core

#: the window of net_m (cpp/sim/runner.hpp kDisplacementWindow)
WINDOW_STEPS = 100
#: the epochs after which the table reads the cumulative coverage (those beyond a run's length are left out)
EARLY_EPOCHS = (1, 10, 50)


@dataclass(frozen=True)
class Motion:
    """A run's movement and decision figures, as a result file holds them.

    Attributes:
        path_m: (E,) length of the centre's path per epoch, metres.
        net_m: (E,) mean net displacement of the centre per 100-step window, per epoch, metres.
        free_steps: (E,) steps whose eight rays met nothing within the IR range.
        decisions: (n_s, n_a) steps at which the controller chose action j in state i (None without the EvITE
            controller).
        sensor_centres: (n_s, 8) the discretisation's sensor centres, in its sensor space (None likewise).
        motor_centres: (n_a, 2) its action centres, steps/s (None likewise).
        sensor_space, ir_table: the space of the sensor centres and the IR table it inverts.
    """

    path_m: np.ndarray
    net_m: np.ndarray
    free_steps: np.ndarray
    decisions: np.ndarray | None = None
    sensor_centres: np.ndarray | None = None
    motor_centres: np.ndarray | None = None
    sensor_space: str | None = None
    ir_table: str | None = None

    @staticmethod
    def from_result_file(z) -> "Motion | None":
        """The figures of a result file's arrays (by key, as evite.readback reads them), or None when it was written
        without them."""
        if "path_m" not in z.files:
            return None
        extra = {}
        if "decisions" in z.files:
            extra = {"decisions": z["decisions"], "sensor_centres": z["sensor_centres"],
                     "motor_centres": z["motor_centres"], "sensor_space": str(z["sensor_space"]),
                     "ir_table": str(z["ir_table"])}
        return Motion(path_m=z["path_m"], net_m=z["net_m"], free_steps=z["free_steps"], **extra)


def nearest_wall_m(centre: np.ndarray, space: str, ir_table: str) -> float:
    """The distance (m) to the nearest wall that a sensor centre reads: that of its largest reading, on the IR
    table's noise-free curve (the IR range where every ray is beyond it)."""
    c = np.asarray(centre, dtype=np.float64)
    top = float(_core.IR_MAX_VALUE)
    if space == "distance":
        closeness = c  # 4095 (1 - d / range)
    else:
        raw = c if space == "raw" else np.expm1(c * np.log(top + 1.0) / top)  # log: 4095 ln(1 + raw) / ln 4096
        closeness = _core.sensor_transform(np.clip(raw, 0, top).astype(np.float32)[None, :], space="distance",
                                           ir_table=ir_table)[0]
    return float(_core.IR_RANGE * (1.0 - float(np.max(closeness)) / top))


def turning_radius_m(left: float, right: float) -> float:
    """The radius (m) of the circle that wheel speeds (left, right) drive the centre on; inf for a straight line,
    0 for a spin on the spot."""
    if left == right:
        return float("inf")
    return abs(_core.AXLE_LENGTH / 2.0 * (left + right) / (right - left))


def run_figures(motion: Motion, p1_run: np.ndarray, steps: int) -> dict:
    """One run's mechanism figures (NaN where the run does not have them)."""
    epochs = motion.path_m.size
    out = {"net_cm_per_100": 100.0 * float(np.mean(motion.net_m)) if epochs else np.nan,
           "path_mm_per_step": 1000.0 * float(np.sum(motion.path_m)) / (epochs * steps) if epochs else np.nan,
           "free_share": float(np.sum(motion.free_steps)) / (epochs * steps) if epochs else np.nan}
    for e in EARLY_EPOCHS:
        out[f"p1_run_{e}"] = float(p1_run[e - 1]) if p1_run is not None and p1_run.size >= e else np.nan
    nan = {"top_state_share": np.nan, "top_state_wall_cm": np.nan, "top_action_share": np.nan, "top_left": np.nan,
           "top_right": np.nan, "top_radius_cm": np.nan}
    d = motion.decisions
    if d is None or d.sum() == 0:
        return {**out, **nan}
    per_state = d.sum(axis=1)
    i = int(np.argmax(per_state))
    j = int(np.argmax(d[i]))
    left, right = (float(x) for x in motion.motor_centres[j])
    return {**out, "top_state_share": float(per_state[i] / d.sum()),
            "top_state_wall_cm": 100.0 * nearest_wall_m(motion.sensor_centres[i], motion.sensor_space, motion.ir_table),
            "top_action_share": float(d[i, j] / per_state[i]), "top_left": left, "top_right": right,
            "top_radius_cm": 100.0 * turning_radius_m(left, right)}


#: the columns of the mechanism table: (key, header, format)
COLUMNS = (("top_state_share", "steps in the top state", "{:.0%}"),
           ("top_state_wall_cm", "its nearest wall (cm)", "{:.1f}"),
           ("top_action_share", "top action's share there", "{:.0%}"),
           ("top_left", "its left (steps/s)", "{:.0f}"),
           ("top_right", "its right (steps/s)", "{:.0f}"),
           ("top_radius_cm", "its turning radius (cm)", "{:.1f}"),
           ("net_cm_per_100", "net displacement per 100 steps (cm)", "{:.1f}"),
           ("path_mm_per_step", "path per step (mm)", "{:.2f}"),
           ("free_share", "steps with no wall in range", "{:.0%}"))


def rows(results, steps: int) -> list[dict]:
    """Per (arena, method), in the order of the results: the median over its runs of every run figure."""
    groups: dict[tuple[str, str], list] = {}
    for r in results:
        if r.motion is not None:
            groups.setdefault((r.arena, r.method), []).append(r)
    out = []
    for (arena, method), runs in groups.items():
        figs = [run_figures(r.motion, r.p1_run, steps) for r in runs]
        row = {"arena": arena, "method": method, "runs": len(runs), "epochs": int(runs[0].motion.path_m.size)}
        for k in figs[0]:
            values = np.array([f[k] for f in figs], dtype=float)
            row[k] = float(np.nanmedian(values)) if (~np.isnan(values)).any() else np.nan
        out.append(row)
    return out


def _cell(value: float, fmt: str) -> str:
    if np.isnan(value):
        return "—"
    if np.isinf(value):
        return "∞"
    return fmt.format(value)


def markdown(rows_: list[dict], labels: dict[str, str]) -> str:
    """The mechanism table, and the cumulative coverage after the first epochs, as Markdown."""
    if not rows_:
        return ""
    head = "| arena | method | " + " | ".join(h for _, h, _ in COLUMNS) + " |"
    lines = ["## What the robot does", "",
             "Medians over runs. The top state is the sensor state the EvITE controller was in most often over the "
             "run; its nearest wall is the distance its centre's largest reading stands for; the top action is "
             "the one chosen most often in that state, its wheel speeds those of the action's centre. Net "
             f"displacement: how far the centre ends from where it stood {WINDOW_STEPS} steps before.", "",
             head, "| --- | --- | " + " | ".join("---:" for _ in COLUMNS) + " |"]
    for r in rows_:
        lines.append(f"| {r['arena']} | {labels.get(r['method'], r['method'])} | "
                     + " | ".join(_cell(r[k], f) for k, _, f in COLUMNS) + " |")
    early = [e for e in EARLY_EPOCHS if any(np.isfinite(r[f"p1_run_{e}"]) for r in rows_)]
    if early:
        lines += ["", "Squares covered since the run began (the `run` measure's p1), after the first epochs, "
                  "median over runs:", "",
                  "| arena | method | " + " | ".join(f"after {e} epoch{'s' if e > 1 else ''}" for e in early) + " |",
                  "| --- | --- | " + " | ".join("---:" for _ in early) + " |"]
        for r in rows_:
            lines.append(f"| {r['arena']} | {labels.get(r['method'], r['method'])} | "
                         + " | ".join(_cell(r[f"p1_run_{e}"], "{:.0f}") for e in early) + " |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- one epoch, step by step

#: a ray closer than this (m) counts as touching the wall
TOUCH_M = 0.01


def epoch_loop(replay) -> dict:
    """One replayed epoch (:class:`evite.experiment.replay.Replay`) step by step: how far and how fast the robot
    went, how often it touched a wall and, for the EvITE controller, how it used its most visited state: the share
    of steps there, how many times it entered it and for how long (the median stay), the action it chose there
    and the mean wheel speeds it set there, the share of steps ending in a collision there and elsewhere, and the
    share of steps in each mode."""
    poses, rays = replay.poses, replay.rays
    path = np.concatenate([[replay.start[:2]], poses[:, :2]])
    collided = np.diff(np.concatenate([[0], replay.so_far[:, 2]])) > 0
    out = {"p1": replay.p1, "collisions": replay.collisions,
           "path_m": float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum()),
           "touching": float(np.mean(rays.min(axis=1) < TOUCH_M)),
           "farthest_m": float(np.linalg.norm(poses[:, :2] - replay.start[:2], axis=1).max())}
    state, action = replay.decisions[:, 1], replay.decisions[:, 2]
    if state[0] < 0:
        return out  # no EvITE controller
    top = int(np.bincount(state).argmax())
    there = state == top
    # the stays in the top state: runs of consecutive steps in it
    edges = np.diff(np.concatenate([[0], there.astype(np.int8), [0]]))
    stays = np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)
    counts = np.bincount(action[there])
    modes = np.bincount(replay.decisions[:, 0], minlength=3) / len(state)
    out.update(babbling=float(modes[0]), curious=float(modes[1]), exploratory=float(modes[2]))
    out.update(top_state=top, top_share=float(there.mean()), stays=int(stays.size),
               median_stay=float(np.median(stays)), top_action=int(counts.argmax()),
               top_action_share=float(counts.max() / there.sum()),
               wheels_there=[float(v) for v in replay.motors[there].mean(axis=0)],
               collided_there=float(collided[there].mean()),
               collided_elsewhere=float(collided[~there].mean()) if (~there).any() else 0.0)
    return out
