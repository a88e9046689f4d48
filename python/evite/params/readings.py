"""Presets (the experiment's scales) and readings (a value for every open modelling choice of the paper)."""

from __future__ import annotations

from evite.params.tree import Config


#: the experiment's scales, as changes to the defaults (the defaults are the paper's scale)
PRESETS: dict[str, dict] = {
    # the paper's scale: 15 runs x 2,000 epochs x 2,000 steps, 200 generations
    "full": {},
    # the same shape, small: what `make run` runs; without the control EvITE whose phase 1 ran on each target
    # arena (evite_local: its phase 1s in graph and maze would triple phase 1's cost, most of the run's)
    "quick": {"experiment.runs": 5, "experiment.epochs": 60, "phase1.generations": 30, "phase1.archive_epochs": 4,
              "clusters.restarts": 3,
              "experiment.methods": ("curiosity", "im", "evite", "braitenberg", "random")},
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


def _open_choices() -> tuple[str, ...]:
    from evite.params.tree import walk

    return tuple(name for name, spec, _ in walk() if spec.open)


#: the open modelling choices: the fields a reading of the paper sets (docs/fidelity.md), each marked ``open`` where
#: it is declared (evite.params.tree)
OPEN_CHOICES = _open_choices()

#: the recorded run of the defaults at the full preset, the one docs/results.md reports: its config file under
#: docs/results/. The tests hold the default tree to it and to docs/results/chosen-reading.toml: a new default
#: changes the field tables' defaults, that file and the record in one commit
DEFAULT_RECORD = "fourth-full-config.toml"

#: named readings of the paper, each as its changes to the defaults, named by what sets it apart. The defaults are
#: ``distance-lineages``, the reading the fidelity screen chose last (docs/fidelity.md); ``footprint-host`` is the
#: project's first reading, under which the results before the screen were made, and reruns them byte for byte;
#: ``footprint-eps900`` and ``shared-raw`` are the ones the screen chose before (docs/history/fidelity.md).
READINGS: dict[str, dict] = {
    # one phase 1 per run, K from the best robots of five independent phase-1 runs, each genome's entropy over its
    # own epsilon-clusters of sensor vectors in the distance space
    "distance-lineages": {},
    # p1 and p2 counted over the run, the 64 ms control step that crosses the arena in the text's 175 steps,
    # phase 1's entropy over the sensor clusters alone, k capped at the e-puck2's 24 x 12 clusters; one phase 1
    # shared by the runs, one lineage, clusters over the whole run, raw IR values
    "shared-raw": {"experiment.phase1_runs": "shared", "phase1.lineages": 1, "phase1.clusters": "run",
                   "clusters.sensor_space": "raw"},
}
#: p1 and p2 per epoch (the disk's footprint), Webots' 32 ms basic time step, phase 1's entropy over sensori-motor
#: pairs, k the epsilon-cluster counts (the host build's capacities)
READINGS["footprint-host"] = {**READINGS["shared-raw"], "experiment.measure": "footprint", "sim.time_step": 0.032,
                              "phase1.entropy": "pairs", "clusters.target": "host"}
#: the first reading with the sensor epsilon doubled to 900 raw units and k capped at the e-puck2's 24 x 12 clusters
READINGS["footprint-eps900"] = {**READINGS["footprint-host"], "clusters.eps_sensor": 900.0, "clusters.target": "epuck2"}

#: the readings' earlier names, by the order they were chosen in, kept as aliases
ALIASES: dict[str, str] = {"first": "footprint-host", "second": "footprint-eps900", "third": "shared-raw",
                           "fourth": "distance-lineages"}
#: every name ``--reading`` takes: the readings' names, then their aliases
READING_NAMES = (*READINGS, *ALIASES)


def reading_name(name: str) -> str:
    """A reading's name, given it or its alias."""
    name = ALIASES.get(name, name)
    if name not in READINGS:
        raise ValueError(f"unknown reading '{name}': choose {', '.join(READINGS)} (or an alias: "
                         f"{', '.join(f'{a} = {n}' for a, n in ALIASES.items())})")
    return name


def reading_changes(name: str) -> dict:
    """A named reading's (or alias's) changes to the defaults."""
    return READINGS[reading_name(name)]


def reading_values(name: str) -> dict:
    """The value of every open choice under a named reading (or its alias): the defaults' with its changes."""
    defaults = Config()
    return {**{k: defaults.get(k) for k in OPEN_CHOICES}, **reading_changes(name)}


def with_reading(config: Config, name: str | None) -> Config:
    """The tree with every open choice set as a named reading sets it (none: unchanged)."""
    if name is None:
        return config
    return config.with_values(reading_values(name))
