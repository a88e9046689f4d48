"""What a phase 1 gave: the figures that say whether its fitness rewarded exploring, and what its archive K holds
for phase 2 (docs/evolution.md, "What a phase 1 gave").

For one finished phase-1 run: the generation since which its elite has been the same genome; the rank correlation,
over the last generation, between each genome's fitness and the squares its evaluation covered (the same
trajectories, rolled out again with the same world seeds, coverage measured); and K's motor repertoire: the share
of its commands with a wheel at full speed, its action clusters that turn left, go straight or turn right, whether
one wheel holds the same full speed in every cluster (then phase 2 can turn one way only), and how many distinct
genomes K re-ran; and the fitness the run's own fitness gives its best network, the Braitenberg avoider and random
wheel speeds (evite.evolution.probe), beside the squares each covers per epoch: does the fitness rank an explorer
first?
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evite import _core
from evite.arenas import arena_text
from evite.evolution.archive import load_archive
from evite.evolution.probe import ROBOTS, reference_fitness
from evite.evolution.run import (STREAM_ARCHIVE, STREAM_EVALUATION, lineage_config, load_best, load_population,
                                 read_log, rollout_spec, world_seeds)
from evite.params import MEASURE_NAMES

#: a wheel command at or beyond this magnitude, steps/s, is at full speed (the network's tanh saturated)
FULL_SPEED = 990.0
#: a wheel at or beyond this magnitude, steps/s, with the same sign in every action cluster, is pinned
PINNED = 940.0
#: an action whose wheels differ by less than this, steps/s, goes straight; otherwise it turns to the slower side
STRAIGHT = 100.0
#: a Curiosity explores when its p1 median reaches this (the paper's Curiosity in its Table 1 has 2,884; docs/
#: fidelity.md) and beats random actions' in the same arena and measure
EXPLORES_P1 = 2000


def motor_repertoire(motors: np.ndarray, centres: np.ndarray) -> dict:
    """K's motor commands (n, 2) and its action clusters' centres (k, 2), steps/s, as figures: ``full_speed``,
    the share of commands with a wheel at full speed; ``left``, ``straight``, ``right``, the clusters turning each
    way (right wheel faster: left); ``pinned``, the wheel held at full speed with one sign in every cluster
    (``"left +"``, ``"right -"``, ...) or ``""``."""
    motors = np.asarray(motors, float).reshape(-1, 2)
    centres = np.asarray(centres, float).reshape(-1, 2)
    turn = centres[:, 1] - centres[:, 0]
    pinned = [f"{name} {'+' if centres[0, w] > 0 else '-'}" for w, name in enumerate(("left", "right"))
              if len(centres) and (np.abs(centres[:, w]) >= PINNED).all()
              and len(np.unique(np.sign(centres[:, w]))) == 1]
    return {"full_speed": float((np.abs(motors) >= FULL_SPEED).any(axis=1).mean()) if len(motors) else 0.0,
            "left": int((turn >= STRAIGHT).sum()), "straight": int((np.abs(turn) < STRAIGHT).sum()),
            "right": int((turn <= -STRAIGHT).sum()), "pinned": ", ".join(pinned)}


def epsilon_centres(vectors: np.ndarray, epsilon: float) -> np.ndarray:
    """The centres of the ε-clusters of vectors (n, d) taken in row order (fresh clusters), (k, d)."""
    v = np.ascontiguousarray(vectors, dtype=np.float32)
    clusters = _core.EpsilonClusters(v.shape[1], float(epsilon))
    clusters.assign(v)
    return np.asarray(clusters.centres)


def last_generation_coverage(config, folder) -> tuple[np.ndarray, np.ndarray] | None:
    """(fitness, squares covered) of each genome of a finished run's last generation: its evaluation's trajectories
    rolled out again in this process, with the same world seeds and options, their coverage measured (the squares
    the disk covered over the evaluation's epochs). None for a run whose best.npz does not hold its last generation.
    A run of several lineages records the last generation of the one its best genome comes from.
    """
    population = load_population(Path(folder) / "best.npz")
    if population is None:
        return None
    genomes, fitness = population
    if config.phase1.lineages > 1:
        # the run records the last generation of the lineage its best genome comes from: that lineage's seeds
        for k in range(config.phase1.lineages):
            theirs = load_population(Path(folder) / f"lineage{k}" / "best.npz")
            if theirs is not None and theirs[0].tobytes() == genomes.tobytes():
                config = lineage_config(config, k)
                break
    source, text, _ = arena_text(config.phase1.arena)
    spec = rollout_spec(config, source, text)
    seeds = world_seeds(config.seed, STREAM_EVALUATION, config.phase1.generations - 1, len(genomes))
    r = _core.rollout_genomes(_core.parse_arena(text, source), np.ascontiguousarray(genomes, np.float32), seeds,
                              coverage=True, **spec.options)
    return np.asarray(fitness, float), np.asarray(r["p1_run"])[:, -1].astype(float)


def rank_correlation(a: np.ndarray, b: np.ndarray) -> float:
    """Spearman's rank correlation of two samples (ties take their mean rank); nan when either is constant."""
    from scipy import stats  # imported here: scipy.stats costs most of a second

    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return float("nan")
    return float(stats.spearmanr(a, b)[0])


def outcome(config, folder, *, motor_centres: np.ndarray | None = None) -> dict:
    """The figures of a finished phase-1 run in ``folder`` under its config: ``elite_since`` (the generation since
    which the best genome kept has been the same, or None for a log without the column), ``fitness_coverage``
    (Spearman's ρ over the last generation, or nan), ``coverage_median`` (of the last generation), K's motor
    repertoire (:func:`motor_repertoire`, over ``motor_centres``: the discretisation's action centres, or by default
    the ε-clusters of K's motor vectors), ``distinct_genomes`` of the ``genomes`` K re-ran, and the reference
    robots' fitness and behaviour (:func:`evite.evolution.probe.reference_fitness`)."""
    folder = Path(folder)
    log = read_log(folder / "log.csv")
    k = load_archive(folder / "archive.npz", config=config)
    centres = motor_centres if motor_centres is not None else epsilon_centres(k.motor_vectors,
                                                                              config.clusters.eps_motor)
    cov = last_generation_coverage(config, folder)
    return {"elite_since": int(log[-1]["elite_since"]) if log and "elite_since" in log[-1] else None,
            "fitness_coverage": rank_correlation(*cov) if cov is not None else float("nan"),
            "coverage_median": float(np.median(cov[1])) if cov is not None else float("nan"),
            **motor_repertoire(k.motor_vectors, centres),
            "distinct_genomes": len({g.tobytes() for g in np.asarray(k.genomes)}), "genomes": len(k.genomes),
            **reference_fitness(config, folder)}


def best_network_p1(config, folder) -> tuple[float, float]:
    """(the best network's, random actions') p1 median over the archive's epochs, from the arena's start, under
    the config's measure (the disk's squares per epoch for ``footprint``, since the first epoch for ``run`` and
    ``run_epochs``; nan for a measure of the centre, which rollouts do not count): the best genome's K re-runs with
    their coverage measured, and random wheel speeds in worlds of the same seeds."""
    key = {"footprint": "p1", "run": "p1_run", "run_epochs": "p1_run"}.get(config.experiment.measure)
    if key is None:
        return float("nan"), float("nan")
    genomes, _ = load_best(Path(folder) / "best.npz", config=config)
    source, text, _ = arena_text(config.phase1.arena)
    arena = _core.parse_arena(text, source)
    epochs = config.phase1.archive_epochs
    options = {**rollout_spec(config, source, text).options, "epochs": epochs, "start_jitter_m": 0.0,
               "start_jitter_rad": 0.0}
    seed = world_seeds(config.seed, STREAM_ARCHIVE, config.phase1.generations, len(genomes))[:1]
    r = _core.rollout_genomes(arena, np.ascontiguousarray(genomes[:1], np.float32), seed, coverage=True, **options)
    world = {k: v for k, v in options.items() if k in {d["name"] for d in _core.FIELDS["world"]}}
    rnd = _core.simulate(arena, _core.RandomController(seed=_core.controller_seed(int(seed[0]))), epochs=epochs,
                         steps=config.sim.steps, seed=int(seed[0]), **world)
    return float(np.median(np.asarray(r[key])[0])), float(np.median(rnd[key]))


def _cell(v, digits: int = 0) -> str:
    if v is None or (isinstance(v, float) and np.isnan(v)):
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v) if v != "" else "—"


def phase1_markdown(rows: list[dict], measure: str, *, note: str = "") -> str:
    """phase1.md: the rows as a table, with what each column says (and ``note``) and how many phase-1 runs
    explore."""
    head = ["arena", "run", "Curiosity p1", "random p1", "explores", "elite since", "ρ(fitness, coverage)",
            "coverage, last generation", "K at full speed", "actions left / straight / right", "pinned wheel",
            "distinct genomes in K", "fitness: best / avoider / random", "squares per epoch: best / avoider / random"]
    lines = ["# Phase 1, run by run", "",
             f"Measure: {MEASURE_NAMES[measure]}. Curiosity p1 is the median over its runs' epochs of the best "
             f"network, beside random actions' in the same arena; it explores at p1 ≥ {EXPLORES_P1} above random "
             "actions'. Elite since: the generation since which the best genome kept is the same genome. ρ: "
             "Spearman's rank correlation, over the last generation, of each genome's fitness with the squares its "
             "evaluation covered (those trajectories rolled out again); coverage: their median. K: the archive's "
             "motor commands with a wheel at full speed (|v| ≥ 990 steps/s); its action clusters turning left "
             "(right wheel 100 steps/s or more faster), going straight, turning right; a wheel at 940 steps/s or "
             "more with one sign in every action cluster (phase 2 then turns one way only); the distinct genomes "
             "K re-ran. Fitness: the run's own fitness (nats) of its best network, the Braitenberg avoider and "
             "random wheel speeds, each the median of 8 evaluations from the arena's start, beside the squares "
             "each covered per epoch (docs/evolution.md, \"What the fitness ranks first\")."
             + (f" {note}" if note else ""), "",
             "| " + " | ".join(head) + " |", "| " + " | ".join(["---"] * 2 + ["---:"] * 8 + ["---", "---:", "---", "---"]) + " |"]
    for r in rows:
        cells = [r["arena"], str(r["run"]), _cell(r["curiosity_p1"]), _cell(r["random_p1"]), _cell(r["explores"]),
                 _cell(r["elite_since"]), _cell(r["fitness_coverage"], 2), _cell(r["coverage_median"]),
                 f"{100 * r['full_speed']:.0f} %", f"{r['left']} / {r['straight']} / {r['right']}", _cell(r["pinned"]),
                 f"{r['distinct_genomes']} of {r['genomes']}",
                 " / ".join(_cell(r[f"fitness_{k}"], 2) for k in ROBOTS),
                 " / ".join(_cell(r[f"squares_{k}"]) for k in ROBOTS)]
        lines.append("| " + " | ".join(cells) + " |")
    measured = [r for r in rows if not np.isnan(r["curiosity_p1"])]
    scored = [r for r in rows if not np.isnan(r["fitness_avoider"])]
    lines += ["", f"Curiosity explores in {sum(r['explores'] for r in measured)} of {len(measured)} phase-1 runs "
              f"measured; a wheel is pinned in {sum(bool(r['pinned']) for r in rows)} of {len(rows)}."]
    if scored:
        lines.append(f"The fitness ranks the avoider above the best network in "
                     f"{sum(r['fitness_avoider'] > r['fitness_best'] for r in scored)} of {len(scored)} runs, and "
                     f"above random wheel speeds in {sum(r['fitness_avoider'] > r['fitness_random'] for r in scored)}; "
                     f"the avoider covers more squares per epoch than the best network in "
                     f"{sum(r['squares_avoider'] > r['squares_best'] for r in scored)}.")
    return "\n".join(lines) + "\n"


