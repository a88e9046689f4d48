"""The phase-1 fitness of reference robots: does the fitness rank an explorer first? (docs/evolution.md, "What the
fitness ranks first")

Three robots are rolled out from the phase-1 arena's start, each for one evaluation (``phase1.eval_epochs``
epochs) in each of a few worlds: a phase 1's best network, the Braitenberg avoider (which covers more of every
arena than any method here) and random wheel speeds. Each robot's evaluations are scored by a fitness made fresh
for that robot alone, so no robot's clusters hold another's states; under ``phase1.clusters = genome`` that is how
phase 1 scores a genome. Beside each fitness: the squares the robot's disk covered per epoch.

:func:`reference_fitness` gives those figures for one phase-1 run under its own fitness (phase1.md's columns);
:func:`probe` scores the same robots under every reading of the entropy fitness asked (``evite probe``), with the
IR noise on or off: a reading whose fitness ranks the avoider below the networks phase 1 evolves, or below random
wheel speeds, cannot be expected to evolve an explorer like it, however long phase 1 searches.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from evite import _core
from evite.arenas import arena_text
from evite.evolution.archive import REWRITE
from evite.evolution.fitness import SensorimotorFitness
from evite.evolution.run import load_best, rollout_spec, world_seeds
from evite.params import Config, read_folder_config

#: the world-seed stream of the probe's robots (evaluations 0, the archive's re-runs 1, the priors 2; 3 derives the
#: lineages' seeds)
STREAM_PROBE = 4
#: worlds each robot is rolled out in (one evaluation each); the figures are medians over them
WORLDS = 8
#: the robots, in the order the tables give them
ROBOTS = ("best", "avoider", "random")


def trajectories(config: Config, genomes: np.ndarray, *, worlds: int = WORLDS,
                 ir_noise_scale: float | None = None) -> dict[str, dict[str, np.ndarray]]:
    """Per robot of :data:`ROBOTS` (``best``: each of ``genomes`` (G, 112) in turn), R evaluations: ``worlds`` (G
    times that for ``best``) of ``phase1.eval_epochs`` epochs each, from the phase-1 arena's start pose (no start
    jitter), in worlds seeded on :data:`STREAM_PROBE`; ``ir_noise_scale`` replaces the tree's. Each robot's dict:
    ``sensors`` (R, E, T, 8) raw and ``motors`` (R, E, T, 2), as phase 1 scores them; per epoch (R, E),
    ``squares`` its disk covered and ``collisions`` (steps in contact)."""
    source, text, _ = arena_text(config.phase1.arena)
    arena = _core.parse_arena(text, source)
    options = rollout_spec(config, source, text).options
    world = {k: v for k, v in options.items() if k in {d["name"] for d in _core.FIELDS["world"]}}
    if ir_noise_scale is not None:
        world["ir_noise_scale"] = float(ir_noise_scale)
    seeds = world_seeds(config.seed, STREAM_PROBE, 0, worlds)
    genomes = np.ascontiguousarray(genomes, np.float32).reshape(-1, _core.GENOME_SIZE)
    robots = {"best": [lambda s, g=g: _core.NeuralController(g) for g in genomes],
              "avoider": [lambda s: _core.BraitenbergController()],
              "random": [lambda s: _core.RandomController(seed=_core.controller_seed(int(s)))]}
    out = {}
    for robot, makers in robots.items():
        runs = [_core.simulate(arena, make(s), epochs=options["epochs"], steps=options["steps"], seed=int(s),
                               record=True, **world) for make in makers for s in seeds]
        out[robot] = {"sensors": np.stack([o["sensors"] for o in runs]).astype(np.float32),
                      "motors": np.stack([o["motors"] for o in runs]).astype(np.float32),
                      "squares": np.stack([o["p1"] for o in runs]).astype(float),
                      "collisions": np.stack([o["collisions"] for o in runs]).astype(float)}
    return out


def _fitness(config: Config, **reading) -> SensorimotorFitness:
    """A fresh entropy fitness of the tree's ε and IR table, with ``reading``'s sensor space and entropy, each
    evaluation's clusters its own."""
    values = {"sensor_space": config.clusters.sensor_space, "entropy": config.fitness()[0],
              "eps_sensor": config.clusters.eps_sensor, **reading}
    return SensorimotorFitness(eps_sensor=values["eps_sensor"], eps_motor=config.clusters.eps_motor,
                               sensor_space=values["sensor_space"], entropy=values["entropy"],
                               ir_table=config.sim.ir_table, clusters="genome")


def _scores(config: Config, traj, **reading) -> dict[str, float]:
    """Per robot, ``fitness_ROBOT``: the median fitness of its evaluations under one reading, and ``states_ROBOT``:
    the median sensor clusters an evaluation made."""
    out = {}
    for robot, t in traj.items():
        fits, states = [], []
        for s, m in zip(t["sensors"], t["motors"]):
            f = _fitness(config, **reading)
            fits.append(f.score(s[None], m[None])[0])
            states.append(f.n_s)
        out[f"fitness_{robot}"], out[f"states_{robot}"] = float(np.median(fits)), float(np.median(states))
    return out


def _behaviour(traj) -> dict[str, float]:
    """Per robot, the medians of its epochs' squares and collisions."""
    return {f"{key}_{robot}": float(np.median(t[key])) for robot, t in traj.items() for key in ("squares", "collisions")}


def entropy_fitness(config: Config) -> bool:
    """Whether the tree's phase-1 fitness is an entropy variant (the probe scores those only)."""
    return config.fitness()[0] in ("pairs", "sensor", "sum")


def reference_fitness(config: Config, folder) -> dict:
    """For the finished phase-1 run in ``folder``, each robot of :data:`ROBOTS` (``best``: the run's best genome)
    over :data:`WORLDS` evaluations: ``fitness_ROBOT``, the median fitness in the run's own entropy fitness (nan
    for another fitness), ``states_ROBOT``, the median sensor clusters of an evaluation (nan likewise), and the
    medians per epoch of :func:`_behaviour`."""
    genomes, _ = load_best(Path(folder) / "best.npz", config=config)
    traj = trajectories(config, genomes[:1])
    scores = _scores(config, traj) if entropy_fitness(config) else {
        f"{k}_{r}": float("nan") for k in ("fitness", "states") for r in ROBOTS}
    return {**scores, **_behaviour(traj)}


#: the readings the probe scores by default: every sensor space and entropy, at ε ÷ 3, ε and 3ε of the tree's
SPACES = ("raw", "distance", "log")
ENTROPIES = ("sensor", "pairs", "sum")
EPS_FACTORS = (1 / 3, 1.0, 3.0)
NOISES = (1.0, 0.0)


def probe(folders, *, spaces=SPACES, entropies=ENTROPIES, eps_factors=EPS_FACTORS, noises=NOISES,
          worlds: int = WORLDS) -> list[dict]:
    """One row per reading (IR noise scale, sensor space, entropy, sensor ε, with the sensor ε of the first tree
    times each of ``eps_factors``): each robot's median fitness and sensor clusters under it, the robots' behaviour
    under that noise (:func:`_behaviour`), and the avoider's rank by fitness (1: the highest). ``best`` is the best
    genome of every phase-1 run in ``folders``, each in ``worlds`` worlds; the first run's tree gives the arena, the
    world and the seeds."""
    folders = [Path(f) for f in folders]
    if not folders:
        raise ValueError("probe: no phase-1 run folder given")
    configs = [read_folder_config(f / "config.toml", todo=REWRITE) for f in folders]
    config = configs[0]
    genomes = np.concatenate([load_best(f / "best.npz", config=c)[0][:1] for f, c in zip(folders, configs)])
    rows = []
    for noise in noises:
        traj = trajectories(config, genomes, worlds=worlds, ir_noise_scale=noise)
        behaviour = _behaviour(traj)
        for space, entropy, factor in itertools.product(spaces, entropies, eps_factors):
            eps = float(config.clusters.eps_sensor) * factor
            scores = _scores(config, traj, sensor_space=space, entropy=entropy, eps_sensor=eps)
            rank = 1 + sum(scores[f"fitness_{k}"] > scores["fitness_avoider"] for k in ROBOTS)
            rows.append({"ir_noise_scale": noise, "sensor_space": space, "entropy": entropy, "eps_sensor": eps,
                         **scores, **behaviour, "avoider_rank": rank, "networks": len(genomes), "worlds": worlds})
    return rows


COLUMNS = ("ir_noise_scale", "sensor_space", "entropy", "eps_sensor",
           *(f"{k}_{r}" for k in ("fitness", "states", "squares", "collisions") for r in ROBOTS),
           "avoider_rank", "networks", "worlds")


def probe_csv(rows: list[dict]) -> str:
    """The probe's rows as CSV (:data:`COLUMNS`)."""
    def cell(v):
        return f"{v:.4f}" if isinstance(v, float) else str(v)

    return "\n".join([",".join(COLUMNS)] + [",".join(cell(r[c]) for c in COLUMNS) for r in rows]) + "\n"


def _three(r: dict, key: str, fmt: str) -> str:
    return " / ".join(format(r[f"{key}_{k}"], fmt) for k in ROBOTS)


def probe_markdown(rows: list[dict], folders) -> str:
    """probe.md: the rows as a table, what they say, in how many readings the avoider ranks first, and how the
    three robots behave."""
    if not rows:
        raise ValueError("probe: no reading to report")
    r0 = rows[0]
    lines = ["# The phase-1 fitness of three robots, reading by reading", "",
             f"Each robot is rolled out from the phase-1 arena's start for one evaluation in each of {r0['worlds']} "
             f"worlds: phase 1's best networks (the best of each of the {r0['networks']} phase-1 runs of "
             f"{', '.join(str(f) for f in folders)}), the Braitenberg avoider and random wheel speeds. Fitness: the "
             "median, in nats, of the entropy of an evaluation's states over ε-clusters of its own, under the "
             "reading of the row; states: the median sensor clusters an evaluation made. Rank: the avoider's "
             "among the three by fitness (1: highest). Each cell gives networks / avoider / random.", "",
             "| IR noise | sensor space | entropy | sensor ε | fitness | sensor states | avoider's rank |",
             "| ---: | --- | --- | ---: | --- | --- | ---: |"]
    for r in rows:
        lines.append(f"| {r['ir_noise_scale']:g} | {r['sensor_space']} | {r['entropy']} | {r['eps_sensor']:g} | "
                     f"{_three(r, 'fitness', '.2f')} | {_three(r, 'states', '.0f')} | {r['avoider_rank']} |")
    first = sum(r["avoider_rank"] == 1 for r in rows)
    above_random = sum(r["fitness_avoider"] > r["fitness_random"] for r in rows)
    lines += ["", f"The avoider ranks first in {first} of {len(rows)} readings, and above random wheel speeds in "
              f"{above_random}.", "", "What each robot does per epoch (medians; networks / avoider / random):", "",
              "| IR noise | squares its disk covered | steps in contact with a wall |", "| ---: | --- | --- |"]
    for noise in dict.fromkeys(r["ir_noise_scale"] for r in rows):
        r = next(r for r in rows if r["ir_noise_scale"] == noise)
        lines.append(f"| {noise:g} | {_three(r, 'squares', '.0f')} | {_three(r, 'collisions', '.0f')} |")
    return "\n".join(lines) + "\n"
