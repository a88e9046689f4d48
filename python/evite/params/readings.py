"""Presets (the experiment's scales) and readings (a value for every open modelling choice of the paper)."""

from __future__ import annotations

from evite.params.tree import Config


#: the experiment's scales, as changes to the defaults (the defaults are the paper's scale)
PRESETS: dict[str, dict] = {
    # the paper's scale: 15 runs x 2,000 epochs x 2,000 steps, 200 generations
    "full": {},
    # the same shape, small: what `make run` runs
    "quick": {"experiment.runs": 5, "experiment.epochs": 60, "phase1.generations": 30, "phase1.archive_epochs": 4, "clusters.restarts": 3},
    # a screen of readings: phase 1 at the paper's scale, 5 runs x 200 epochs in the arena phase 1 learns in,
    # the two references beside the three methods; 3 k-means restarts, as quick has
    "screen": {"experiment.arenas": ("easy",),
               "experiment.methods": ("curiosity", "im", "evite", "braitenberg", "random"),
               "experiment.runs": 5, "experiment.epochs": 200, "clusters.restarts": 3},
}


def preset(name: str, base: Config | None = None) -> Config:
    """The defaults (or ``base``) at a preset's scale."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset '{name}': choose {', '.join(PRESETS)}")
    return (base or Config()).with_values(PRESETS[name])


# ---------------------------------------------------------------- readings


#: the open modelling choices: the fields a reading of the paper sets (docs/fidelity.md)
OPEN_CHOICES = ("sim.ir_table", "sim.contact", "sim.wall_friction", "clusters.sensor_space", "clusters.eps_sensor",
                "clusters.eps_motor", "clusters.target", "clusters.kmeans_input", "phase1.entropy", "phase1.eval_epochs",
                "phase1.reevaluate_parents",
                "phase1.start_jitter_m", "phase1.start_jitter_rad", "phase2.babble_test", "phase2.babble_threshold",
                "phase2.motor_vector", "phase2.lam", "phase2.mu", "phase2.alpha", "experiment.phase1_runs",
                "experiment.measure", "sim.time_step")

#: the reading every command runs unless ``--reading`` or ``--config`` says otherwise
DEFAULT_READING = "third"
#: the recorded run of the default reading at the full preset, the one docs/results.md reports: its config file under
#: docs/results/. The tests hold the default tree to it, and this name, DEFAULT_READING and the reading's values to
#: the block that ends docs/fidelity.md: a new default changes them, that block and the record in one commit
DEFAULT_RECORD = "third-full-config.toml"

#: named readings of the paper: a value for every open choice. ``first`` is the project's first reading, under
#: which the results before the fidelity screen were made; it reruns them byte for byte.
READINGS: dict[str, dict] = {
    "first": {"sim.ir_table": "webots2022", "sim.contact": "slide", "sim.wall_friction": 1.0,
              "clusters.sensor_space": "raw", "clusters.eps_sensor": 450.0, "clusters.eps_motor": 150.0,
              "clusters.target": "host", "clusters.kmeans_input": "vectors", "phase1.entropy": "pairs",
              "phase1.eval_epochs": 1, "phase1.reevaluate_parents": False,
              "phase1.start_jitter_m": 0.0, "phase1.start_jitter_rad": 0.0, "phase2.babble_test": "all_below",
              "phase2.babble_threshold": 0, "phase2.motor_vector": "redraw", "phase2.lam": 500, "phase2.mu": 60,
              "phase2.alpha": 0.5, "experiment.phase1_runs": "shared", "experiment.measure": "footprint",
              "sim.time_step": 0.032},
}
#: ``second``: the reading the fidelity screen chose by its rule (docs/fidelity.md): the first reading with the sensor
#: epsilon doubled to 900 raw units and the discretisation capped at the e-puck2's 24 x 12 clusters
READINGS["second"] = {**READINGS["first"], "clusters.eps_sensor": 900.0, "clusters.target": "epuck2"}
#: ``third``: the reading the second round chose by its rule (docs/fidelity.md, "The second round"): the first reading
#: with p1 and p2 counted over the run, the 64 ms control step that crosses the arena in the text's 175 steps, phase
#: 1's entropy over the sensor clusters alone, and the discretisation capped at the e-puck2's 24 x 12 clusters
READINGS["third"] = {**READINGS["first"], "experiment.measure": "run", "sim.time_step": 0.064,
                     "phase1.entropy": "sensor", "clusters.target": "epuck2"}


def default_config(base: Config | None = None) -> Config:
    """The tree every command starts from: the defaults (or ``base``) under the default reading."""
    return with_reading(base or Config(), DEFAULT_READING)


def with_reading(config: Config, name: str | None) -> Config:
    """The tree with the values of a named reading (none: unchanged)."""
    if name is None:
        return config
    if name not in READINGS:
        raise ValueError(f"unknown reading '{name}': choose {', '.join(READINGS)}")
    return config.with_values(READINGS[name])
