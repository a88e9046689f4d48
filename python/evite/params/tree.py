"""The configuration tree: its sections, the whole tree (:class:`Config`) and the fields by dotted name."""

from __future__ import annotations

import dataclasses

from evite.params import fitness_fields as _fitness
from evite.params import method_fields as _methods
from evite.params.spec import (CPP_FIELDS, SENSOR_MODEL, Section, Spec, _SECTION_NAMES, _kind, cpp_fields,
                               cpp_fields_held, cpp_param, cpp_section, param)
from evite.target import parse_target


#: the robot and its world: an epoch's steps, then every option of the C++ world (WorldOptions)
SimParams = cpp_section("SimParams", "The robot and its world (docs/simulator.md).",
                        [("steps", int, cpp_param("rollout.steps")),
                         # Webots' basic time step was the default until the paper's 175 steps were read
                         *cpp_fields("world", open=("time_step", "ir_table", "contact", "wall_friction"),
                                     absent={"time_step": 0.032})],
                        module=__name__)


@dataclasses.dataclass(frozen=True)
class Phase1Params(Section):
    """The curiosity-driven evolution (docs/evolution.md)."""

    arena: str = param("easy", "the arena phase 1 learns in: a name or an .arena file")
    generations: int = param(200, "populations evaluated, generation 0 included", lo=1)
    algo: str = param("es", "the strategy: the plus-selection ES (parents + offspring) or CMA-ES",
                      choices=("es", "cmaes"))
    parents: int = param(5, "ES parents kept each generation, and the number of best genomes saved", lo=1)
    offspring: int = param(20, "genomes evaluated each generation (the ES's offspring, CMA-ES's population)", lo=2)
    eval_epochs: int = cpp_param("rollout.epochs", "epochs per evaluation; the fitness is their mean entropy", open=True)
    init_scale: float = param(1.0, "std of the weights of generation 0 (CMA-ES: its sigma0)", lo=0, above=True)
    sigma0: float = param(0.5, "the ES's initial mutation step size", lo=0, above=True)
    archive_epochs: int = param(10, "epochs each of the best genomes is re-run for the archive K", lo=1)
    reevaluate_parents: bool = param(False, "the ES rolls its parents out again each generation instead of keeping "
                                     "their first fitness", open=True)
    start_jitter_m: float = cpp_param("rollout.start_jitter_m", open=True)
    start_jitter_rad: float = cpp_param("rollout.start_jitter_rad", open=True)
    entropy: str = cpp_param("score.entropy", open=True, absent="pairs")
    clusters: str = param("genome", "whose epsilon-clusters a genome's entropy counts: one set grown over the whole run "
                          "from every genome's trajectories, or the genome's own, grown from its trajectories alone",
                          choices=("run", "genome"), open=True, absent="run")
    lineages: int = param(5, "independent phase-1 runs the best genomes are taken from: 1, the run itself; L, L runs "
                          "seeded apart, and their bests, the best of each first, in turn (K then holds robots of "
                          "distinct lineages; each run costs a phase 1)", lo=1, open=True, absent=1, added=True)
    best_of: str = param("parents", "the best genomes phase 1 gives (Curiosity's network and the archive K's): the "
                         "parents kept by the strategy at the end, or the genomes evaluated in the last generation, "
                         "ranked by their scores there", choices=("parents", "generation"), open=True,
                         absent="parents")

    def check(self) -> None:
        if self.reevaluate_parents and self.algo != "es":
            raise ValueError("config field 'phase1.reevaluate_parents' needs phase1.algo = es (CMA-ES keeps no parents)")
        if self.parents > self.offspring:
            raise ValueError(f"config field 'phase1.parents' must be <= phase1.offspring ({self.offspring}), "
                             f"got {self.parents}")


@dataclasses.dataclass(frozen=True)
class ClusterParams(Section):
    """The epsilon-clustering of phase 1's fitness and the k-means of phase 2's discretisation."""

    sensor_space: str = cpp_param("score.sensor_space", open=True, absent="raw")
    eps_sensor: float = cpp_param("controller.eps_sensor", "sensor epsilon of phase 1's clustering and of the k-means "
                                  "count (the paper's 450)", open=True)
    eps_motor: float = cpp_param("controller.eps_motor", "motor epsilon of phase 1's clustering and of the k-means "
                                 "count, Euclidean on (left, right)", open=True)
    kmeans_input: str = param("vectors", "what the sensor k-means runs on: every sensor vector of the archive, the "
                              "distinct ones (duplicates removed), or the archive's epsilon-cluster centres (so that "
                              "each region of the sensor space weighs the same)",
                              choices=("vectors", "unique", "eps_centres"), open=True)
    restarts: int = param(10, "k-means restarts P; the lowest distortion is kept", lo=1)
    target: str = param("epuck2", "the controller build the tables must fit: host (k is the epsilon-cluster count), "
                        "epuck2 or SxAxLxM capacities (k capped at them; docs/controller.md)", open=True,
                        absent="host")

    def check(self) -> None:
        try:
            parse_target(self.target)
        except ValueError as e:
            raise ValueError(f"config field 'clusters.target': {e}") from None


#: the controller's parameters that its discretisation gives: those the sim and clusters sections already hold (its
#: epsilons, and the sensor model's fields, _core.SENSOR_MODEL); every other parameter of the C++ controller is a field
#: of phase2
DISCRETISATION_FIELDS = cpp_fields_held("controller", SimParams, ClusterParams)

#: the archives EvITE's tables may be filled from (phase2.prior; evite.phase2.priors)
PRIORS = ("curiosity", "braitenberg", "random")

#: the EvITE controller: every parameter of the C++ controller (ControllerParams) that the discretisation does not give,
#: then what EvITE starts from
Phase2Params = cpp_section("Phase2Params", "The EvITE controller (docs/controller.md).",
                           [*cpp_fields("controller", exclude=DISCRETISATION_FIELDS,
                                        open=("babble_test", "babble_threshold", "motor_vector", "lam", "mu", "alpha")),
                            ("prior", str, param("curiosity", "the trajectories EvITE's tables are filled from: phase "
                                                 "1's archive K (the paper), or as many of the Braitenberg avoider's or "
                                                 "of random wheel speeds in the phase-1 arena; the discretisation is "
                                                 "K's in each case", choices=PRIORS, absent="curiosity",
                                                 added=True))],
                           module=__name__)


#: the methods of the experiment (evite.methods.builtin); evite_local is the control whose phase 1 ran on the target
#: arena; braitenberg and random are references that learn nothing: the e-puck's classic obstacle avoider, and
#: random wheel speeds. Any other registered method, or package.module:Factory, may stand beside them
METHODS = ("curiosity", "im", "evite", "evite_local", "braitenberg", "random")


#: what p1 counts under each coverage measure (experiment.measure), in the words Table 1's title gives
MEASURE_NAMES = {"footprint": "disk footprint per epoch", "centre": "centre per epoch",
                 "run": "cumulative per run", "run_epochs": "cumulative per run, p2 in two epochs",
                 "run_centre": "centre, cumulative per run"}


@dataclasses.dataclass(frozen=True)
class ExperimentParams(Section):
    """The paper's experiment (docs/experiment.md)."""

    arenas: tuple[str, ...] = param(("easy", "graph", "maze"), "target arenas: names or .arena files")
    # registered names (evite methods lists them) or package.module:Factory: the tree's check finds each
    methods: tuple[str, ...] = param(METHODS, "methods run in every arena")
    runs: int = param(15, "independent runs per (arena, method)", lo=1)
    epochs: int = param(2000, "epochs per run; the robot restarts at the start pose each epoch", lo=1)
    snapshot_epoch: int = param(0, "the early visit map of Fig. 3 is taken after this many epochs; "
                                "0 means a quarter of the epochs (the paper's 500 of 2,000)", lo=0)
    phase1_runs: str = param("per_run", "one phase 1 shared by every run of an arena, or one seeded phase 1 per run",
                             choices=("shared", "per_run"), open=True, absent="shared")
    measure: str = param("run", "what p1 and p2 count: squares the disk covers in an epoch, squares its centre "
                         "enters in an epoch, squares covered since the run began (read at each epoch's end; run: p2 "
                         "covered twice, run_epochs: p2 covered in two epochs), or squares the centre entered since "
                         "the run began", choices=tuple(MEASURE_NAMES), open=True,
                         absent="footprint")

    def check(self) -> None:
        if self.snapshot_epoch > self.epochs:
            raise ValueError(f"config field 'experiment.snapshot_epoch' must be <= experiment.epochs ({self.epochs}), "
                             f"got {self.snapshot_epoch}")

    def snapshot(self) -> int:
        """The epoch count after which the early visit map is taken."""
        return self.snapshot_epoch or max(1, self.epochs // 4)


SECTIONS = {"sim": SimParams, "phase1": Phase1Params, "clusters": ClusterParams, "phase2": Phase2Params,
            "experiment": ExperimentParams}
_SECTION_NAMES.update({cls: name for name, cls in SECTIONS.items()})


@dataclasses.dataclass(frozen=True)
class Config(Section):
    """The whole tree: everything that decides a run's results."""

    seed: int = param(0, "every random draw of a run derives from it", lo=0, hi=2**63 - 1)
    sim: SimParams = dataclasses.field(default_factory=SimParams)
    phase1: Phase1Params = dataclasses.field(default_factory=Phase1Params)
    clusters: ClusterParams = dataclasses.field(default_factory=ClusterParams)
    phase2: Phase2Params = dataclasses.field(default_factory=Phase2Params)
    experiment: ExperimentParams = dataclasses.field(default_factory=ExperimentParams)
    #: the plug-in methods' fields (evite.params.method_fields): ((name, ((key, value), ...)), ...), made when checked
    method_params: tuple = dataclasses.field(default=(), metadata={"methods": True})
    #: phase 1's fitness when it is not the entropy of phase1.entropy (evite.params.fitness_fields): ((key, value), ...)
    fitness_params: tuple = dataclasses.field(default=(), metadata={"fitness": True})

    # ---- dotted names

    def check(self) -> None:
        try:
            parse_target(self.clusters.target).check_windows(self.phase2.lam, self.phase2.mu)
        except ValueError as e:
            raise ValueError(f"config fields 'phase2.lam', 'phase2.mu': {e}") from None
        given = {name: dict(items) for name, items in self.method_params}
        object.__setattr__(self, "method_params", _methods.records(self.experiment.methods, given))
        object.__setattr__(self, "fitness_params", _fitness.record(self.phase1.entropy, dict(self.fitness_params)))

    def fitness(self) -> tuple[str, dict]:
        """Phase 1's fitness: its name in the ``evite.fitness`` group and its parameters."""
        given = dict(self.fitness_params)
        return given.pop("name", self.phase1.entropy), {k: v for k, v in given.items() if k not in ("package", "version")}

    def method_values(self, method: str) -> dict:
        """A method's parameters as the tree holds them (its package and version left out; {} for none)."""
        items = dict(dict(self.method_params).get(method, ()))
        return {k: v for k, v in items.items() if k not in ("package", "version")}

    def get(self, name: str):
        """The value of a field by its dotted name (``phase2.alpha``, ``seed``, ``method.NAME.KEY``)."""
        if _methods.is_method_field(name) or _fitness.is_fitness_field(name):
            return {**_methods.as_dotted(self.method_params), **_fitness.as_dotted(self.fitness_params)}[name]
        section, field = _split(name)
        return getattr(getattr(self, section), field) if section else getattr(self, field)

    def with_values(self, values: dict) -> "Config":
        """A copy with fields set by dotted name (a plug-in method's as ``method.NAME.KEY``); ValueError on an
        unknown name or a bad value."""
        top: dict = {}
        per: dict[str, dict] = {}
        plugin = {name: value for name, value in values.items() if _methods.is_method_field(name)}
        fitness = {_fitness.key(name): value for name, value in values.items() if _fitness.is_fitness_field(name)}
        entropy = fitness.get("name") in _fitness.ENTROPIES
        if entropy:  # an entropy variant is phase1.entropy's choice, and the fitness then has no table
            values = {"phase1.entropy": fitness.pop("name"), **values}
        for name, value in values.items():
            if name in plugin or _fitness.is_fitness_field(name):
                continue
            section, field = _split(name)
            if section:
                per.setdefault(section, {})[field] = value
            else:
                top[field] = value
        changes = dict(top)
        for section, fields in per.items():
            changes[section] = dataclasses.replace(getattr(self, section), **fields)
        if plugin:
            methods = changes["experiment"].methods if "experiment" in changes else self.experiment.methods
            given = _methods.merged(self.method_params, plugin, methods)
            changes["method_params"] = tuple((name, tuple(v.items())) for name, v in given.items())
        if entropy:
            changes["fitness_params"] = tuple(fitness.items())
        elif fitness:
            current = dict(self.fitness_params)
            if fitness.get("name", current.get("name")) != current.get("name"):
                current = {}  # another fitness: none of the other's fields
            changes["fitness_params"] = tuple({**current, **fitness}.items())
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Every field by dotted name, in declaration order (lists for tuples), the plug-in methods' last."""
        out = {name: (list(v) if isinstance(v, tuple) else v) for name, _, v in walk(self)}
        return {**out, **_methods.as_dotted(self.method_params), **_fitness.as_dotted(self.fitness_params)}

    def identity(self) -> dict:
        """What a run of this tree is a function of, by dotted name (:meth:`to_dict` without the fields added after
        runs were recorded without them, where they stand at the value those runs had: ``Spec.added``): what a run
        file's hash and phase 1's key are taken over."""
        return {k: v for k, v in self.to_dict().items() if not (k in _ADDED and v == _ADDED[k])}

    def diff(self, other: "Config") -> list[str]:
        """Dotted names of the fields whose values differ."""
        a, b = self.to_dict(), other.to_dict()
        return [k for k in dict.fromkeys([*a, *b]) if a.get(k) != b.get(k)]


def _split(name: str) -> tuple[str, str]:
    if not isinstance(name, str):
        raise ValueError(f"a config field name must be a string, got {name!r}")
    parts = name.split(".")
    if len(parts) == 1 and parts[0] in _TOP_FIELDS:
        return "", parts[0]
    if len(parts) == 2 and parts[0] in SECTIONS and parts[1] in _field_names(SECTIONS[parts[0]]):
        return parts[0], parts[1]
    raise ValueError(f"unknown config field '{name}' (fields: {', '.join(field_names())})")


def _field_names(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


_TOP_FIELDS = [f.name for f in dataclasses.fields(Config) if f.name not in SECTIONS and "spec" in f.metadata]


def walk(config: Config | None = None):
    """Yields (dotted name, Spec, value) of every field, in declaration order (defaults when config is None)."""
    config = config if config is not None else Config()
    for f in dataclasses.fields(Config):
        if f.name in SECTIONS:
            section = getattr(config, f.name)
            for g in dataclasses.fields(section):
                yield f"{f.name}.{g.name}", g.metadata["spec"], getattr(section, g.name)
        elif "spec" in f.metadata:  # the plug-in methods' fields are walked by evite.params.method_fields
            yield f.name, f.metadata["spec"], getattr(config, f.name)


def cpp_values(tree, struct: str) -> dict:
    """What a tree (a Config or one of its sections) gives the fields of a C++ struct (``world``, ``rollout``,
    ``score`` or ``controller``), by their C++ names: keyword arguments of the binding that takes that struct. A
    sensor-model field (``SENSOR_MODEL``: ``sim.ir_table``, ``clusters.sensor_space``) gives every struct that holds
    it."""
    out = {}
    for f in dataclasses.fields(tree):
        value = getattr(tree, f.name)
        if isinstance(value, Section):
            out.update(cpp_values(value, struct))
        elif "spec" in f.metadata and (where := f.metadata["spec"].cpp_field()) and (
                where[0] == struct or (where[1] in SENSOR_MODEL and where[1] in CPP_FIELDS[struct])):
            out[where[1]] = value
    return out


def field_names() -> list[str]:
    """Every dotted field name."""
    return [name for name, _, _ in walk()]


def field_kind(name: str):
    """The Python type of a field: int, float, str, bool or tuple[str, ...]."""
    section, field = _split(name)
    return _kind(SECTIONS[section] if section else Config, field)


def field_spec(name: str) -> Spec:
    section, field = _split(name)
    cls = SECTIONS[section] if section else Config
    return next(f.metadata["spec"] for f in dataclasses.fields(cls) if f.name == field)


def parse_value(name: str, text: str):
    """A field's value from its text on the command line (lists comma-separated); ValueError naming the field."""
    kind = field_kind(name)
    text = text.strip()
    try:
        if kind is bool:
            if text.lower() in ("true", "1", "yes", "on"):
                return True
            if text.lower() in ("false", "0", "no", "off"):
                return False
            raise ValueError
        if kind is int:
            return int(text)
        if kind is float:
            return float(text)
        if kind is str:
            return text
        return tuple(x.strip() for x in text.split(",") if x.strip())
    except ValueError:
        what = {bool: "true or false", int: "an integer", float: "a number"}.get(kind, "a value")
        raise ValueError(f"config field '{name}' must be {what}, got {text!r}") from None


def absent_values(names=None) -> dict:
    """The value each field had for what was written before it existed, by dotted name (``Spec.absent``, else
    its default, which has not changed since): of the fields named, or of every field."""
    return {name: (spec.absent if spec.absent is not None else value) for name, spec, value in walk()
            if names is None or name in names}


#: the fields left out of a tree's identity (Spec.added), and the value at which they are: what runs had before them
_ADDED = absent_values([name for name, spec, _ in walk() if spec.added])
