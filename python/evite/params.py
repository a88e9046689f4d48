"""The configuration tree: every parameter of a run, declared once.

A run is decided by one :class:`Config`: the top-level ``seed`` and five
sections, ``sim`` (the robot and its world), ``phase1`` (the evolution),
``clusters`` (the ε-clustering of phase 1 and the k-means discretisation of
phase 2), ``phase2`` (the EvITE controller) and ``experiment`` (arenas,
methods, runs). Each field is declared here once, with its default, unit,
range and one-line meaning; where the C++ core has the default, it comes from
``_core.defaults()`` rather than being typed again. From this one declaration
come the checks, the TOML files every run folder holds (``config.toml``,
which reruns the run), the command-line flags and the dotted names that
``evite sweep`` takes.

How a run is carried out (executor, workers, progress bars, output folder) is
not part of the tree: the same tree gives the same bytes on any executor.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import tomllib
import typing
from pathlib import Path

from evite import _core
from evite.target import parse_target

_CPP = _core.defaults()

#: the format of the TOML files, written on their first line
TOML_FORMAT = "evite-config-1"
#: a table of facts about a run (arena file, hashes, cluster counts): written beside the tree, never read as parameters
FACTS_TABLE = "run"


@dataclasses.dataclass(frozen=True)
class Spec:
    """What the tree knows of one field besides its default.

    Attributes:
        doc: one line: what the field means.
        unit: its unit, or "" when it has none.
        lo, hi: the closed range of a number (None: unbounded on that side).
        above: the number must be strictly greater than ``lo``.
        choices: the accepted strings (for a str, or each item of a list).
        source: where the default comes from: ``"cpp:SECTION.NAME"`` or ``""``.
    """

    doc: str
    unit: str = ""
    lo: float | None = None
    hi: float | None = None
    above: bool = False
    choices: tuple[str, ...] | None = None
    source: str = ""

    def range_text(self) -> str:
        if self.choices is not None:
            return "one of " + ", ".join(self.choices)
        if self.lo is None and self.hi is None:
            return ""
        lo = "" if self.lo is None else (f"> {_num(self.lo)}" if self.above else f">= {_num(self.lo)}")
        hi = "" if self.hi is None else f"<= {_num(self.hi)}"
        return " and ".join(x for x in (lo, hi) if x)


def _num(x) -> str:
    if isinstance(x, int):
        return str(x)
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def param(default, doc: str, *, unit: str = "", lo=None, hi=None, above: bool = False, choices=None, source: str = ""):
    """A field of a section: its default and its Spec."""
    spec = Spec(doc=doc, unit=unit, lo=lo, hi=hi, above=above, choices=tuple(choices) if choices else None,
                source=source)
    return dataclasses.field(default=default, metadata={"spec": spec})


def cpp_param(key: str, doc: str, *, unit: str = "", lo=None, hi=None, above: bool = False, choices=None):
    """A field whose default is the C++ core's (``_core.defaults()[SECTION][NAME]``, key ``SECTION.NAME``)."""
    section, name = key.split(".")
    try:
        default = _CPP[section][name]
    except KeyError:
        raise RuntimeError(f"the C++ core has no default '{key}'") from None
    return param(default, doc, unit=unit, lo=lo, hi=hi, above=above, choices=choices, source=f"cpp:{key}")


class Section:
    """A frozen dataclass of fields made by :func:`param`; checked when made."""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if isinstance(getattr(self, f.name), Section):
                continue
            _check_value(self, f)
        self.check()

    def check(self) -> None:
        """Rules between fields of the section (ValueError naming the field)."""

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)


@functools.lru_cache(maxsize=None)
def _hints(section_cls) -> dict:
    return typing.get_type_hints(section_cls)


def _kind(section_cls, name: str):
    return _hints(section_cls)[name]


def _check_value(section, f: dataclasses.Field) -> None:
    spec: Spec = f.metadata["spec"]
    value = getattr(section, f.name)
    where = f"{_section_name(type(section))}{f.name}"
    kind = _kind(type(section), f.name)

    def bad(what: str):
        raise ValueError(f"config field '{where}' {what}, got {value!r}")

    if kind is bool:
        if not isinstance(value, bool):
            bad("must be true or false")
        return
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            bad("must be an integer")
    elif kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            bad("must be a finite number")
        object.__setattr__(section, f.name, float(value))
        value = float(value)
    elif kind is str:
        if not isinstance(value, str) or not value:
            bad("must be a non-empty string")
        if spec.choices is not None and value not in spec.choices:
            bad(f"must be one of {', '.join(spec.choices)}")
        return
    else:  # tuple[str, ...]
        if isinstance(value, list):
            value = tuple(value)
            object.__setattr__(section, f.name, value)
        if not isinstance(value, tuple) or not value or not all(isinstance(x, str) and x for x in value):
            bad("must be a non-empty list of strings")
        if spec.choices is not None:
            for x in value:
                if x not in spec.choices:
                    bad(f"has '{x}': each must be one of {', '.join(spec.choices)}")
        if len(set(value)) != len(value):
            bad("lists an item twice")
        return
    if spec.lo is not None and (value <= spec.lo if spec.above else value < spec.lo):
        bad(f"must be {spec.range_text()}")
    if spec.hi is not None and value > spec.hi:
        bad(f"must be {spec.range_text()}")


_SECTION_NAMES: dict[type, str] = {}


def _section_name(cls) -> str:
    name = _SECTION_NAMES.get(cls, "")
    return f"{name}." if name else ""


# ---------------------------------------------------------------- the sections


@dataclasses.dataclass(frozen=True)
class SimParams(Section):
    """The robot and its world (docs/simulator.md)."""

    steps: int = cpp_param("rollout.steps", "control steps per epoch (32 ms each)", unit="steps", lo=1)
    motor_noise: float = cpp_param("world.motor_noise", "std of each wheel speed's noise", unit="fraction of the command",
                                   lo=0)
    ir_noise_scale: float = cpp_param("world.ir_noise_scale", "multiplies the IR lookup table's noise fractions (0: noise-free)",
                                      lo=0)
    ir_table: str = cpp_param("world.ir_table", "the IR lookup table: Webots R2022's with its noise, or Webots 6-7's "
                              "noise-free one", choices=_core.OPTIONS["ir_table"])
    contact: str = cpp_param("world.contact", "how the disk meets a wall: it slides along it, its wheels grip (no "
                             "sideways slip), or Coulomb friction", choices=_core.OPTIONS["contact"])
    wall_friction: float = cpp_param("world.wall_friction", "the friction coefficient of walls and bodies under "
                                     "contact = friction", lo=0)


@dataclasses.dataclass(frozen=True)
class Phase1Params(Section):
    """The curiosity-driven evolution (docs/evolution.md)."""

    arena: str = param("easy", "the arena phase 1 learns in: a name or an .arena file")
    generations: int = param(200, "populations evaluated, generation 0 included", lo=1)
    algo: str = param("es", "the strategy: the (mu+lambda)-ES or CMA-ES", choices=("es", "cmaes"))
    parents: int = param(5, "ES parents mu kept each generation, and the number of best genomes saved", lo=1)
    offspring: int = param(20, "genomes evaluated each generation (the ES's lambda)", lo=2)
    eval_epochs: int = cpp_param("rollout.epochs", "epochs per evaluation; the fitness is their mean entropy", lo=1)
    init_scale: float = param(1.0, "std of the weights of generation 0 (CMA-ES: its sigma0)", lo=0, above=True)
    sigma0: float = param(0.5, "the ES's initial mutation step size", lo=0, above=True)
    archive_epochs: int = param(10, "epochs each of the best genomes is re-run for the archive K", lo=1)
    reevaluate_parents: bool = param(False, "the ES rolls its parents out again each generation instead of keeping "
                                     "their first fitness")
    start_jitter_m: float = cpp_param("rollout.start_jitter_m", "std of each evaluation epoch's start position offset",
                                      unit="m", lo=0)
    start_jitter_rad: float = cpp_param("rollout.start_jitter_rad", "std of each evaluation epoch's start heading offset",
                                        unit="rad", lo=0)
    entropy: str = cpp_param("score.entropy", "the fitness's entropy: of (sensor, motor) cluster pairs, of the sensor "
                             "clusters alone, or the sum of both spaces' entropies", choices=_core.OPTIONS["entropy"])

    def check(self) -> None:
        if self.reevaluate_parents and self.algo != "es":
            raise ValueError("config field 'phase1.reevaluate_parents' needs phase1.algo = es (CMA-ES keeps no parents)")
        if self.parents > self.offspring:
            raise ValueError(f"config field 'phase1.parents' must be <= phase1.offspring ({self.offspring}), "
                             f"got {self.parents}")


@dataclasses.dataclass(frozen=True)
class ClusterParams(Section):
    """The epsilon-clustering of phase 1's fitness and the k-means of phase 2's discretisation."""

    sensor_space: str = cpp_param("score.sensor_space", "the space sensor vectors are clustered in: raw IR values, "
                                  "linear in distance (the IR table inverted), or log of the raw value",
                                  choices=_core.OPTIONS["sensor_space"])
    eps_sensor: float = param(450.0, "sensor epsilon (the paper's 450)", unit="units of the sensor space", lo=0,
                              above=True)
    eps_motor: float = param(150.0, "motor epsilon, Euclidean on (left, right)", unit="steps/s", lo=0, above=True)
    kmeans_input: str = param("vectors", "what the sensor k-means runs on: every sensor vector of the archive, the "
                              "distinct ones (duplicates removed), or the archive's epsilon-cluster centres (so that "
                              "each region of the sensor space weighs the same)",
                              choices=("vectors", "unique", "eps_centres"))
    restarts: int = param(10, "k-means restarts P; the lowest distortion is kept", lo=1)
    target: str = param("host", "the controller build the tables must fit: host (k is the epsilon-cluster count), "
                        "epuck2 or SxAxLxM capacities (k capped at them; docs/controller.md)")

    def check(self) -> None:
        try:
            parse_target(self.target)
        except ValueError as e:
            raise ValueError(f"config field 'clusters.target': {e}") from None


@dataclasses.dataclass(frozen=True)
class Phase2Params(Section):
    """The EvITE controller (docs/controller.md)."""

    lam: int = cpp_param("controller.lam", "window lambda: next states kept per (state, action) pair", lo=1,
                         hi=_core.Controller.MAX_LAMBDA)
    mu: int = cpp_param("controller.mu", "window mu: visits of a state whose actions the exploratory mode counts", lo=1,
                        hi=_core.Controller.MAX_MU)
    alpha: float = cpp_param("controller.alpha", "weight of the leaving term in the curious score", lo=0, hi=1)
    curious_probability: float = cpp_param("controller.curious_probability",
                                           "probability of the curious mode once out of babbling", lo=0, hi=1)
    babble_threshold: int = cpp_param("controller.babble_threshold",
                                      "babbling while every |Z(i, j)| is below it; 0 means lam", lo=0)
    sample_tries: int = cpp_param("controller.sample_tries",
                                  "motor draws inside the cluster's box before taking its centre", lo=0, hi=65535)
    babble_test: str = cpp_param("controller.babble_test", "when a state babbles: every |Z(i, j)| below the threshold, "
                                 "some action never tried, or the sum of |Z(i, j)| below the threshold",
                                 choices=_core.OPTIONS["babble_test"])
    motor_vector: str = cpp_param("controller.motor_vector", "a new decision and motor vector every step, or both held "
                                  "while the state stays", choices=_core.OPTIONS["motor_vector"])

    def check(self) -> None:
        most = self.lam * _core.Controller.MAX_ACTION_CLUSTERS if self.babble_test == "sum_below" else self.lam
        if self.babble_threshold > most:
            what = "phase2.lam x the action clusters" if self.babble_test == "sum_below" else "phase2.lam"
            raise ValueError(f"config field 'phase2.babble_threshold' must be <= {what} ({most}) with babble_test "
                             f"{self.babble_test}, got {self.babble_threshold}")


#: the methods of the experiment; evite_local is the control whose phase 1 ran on the target arena; braitenberg and
#: random are references that learn nothing: the e-puck's classic obstacle avoider, and random wheel speeds
METHODS = ("curiosity", "im", "evite", "evite_local", "braitenberg", "random")


@dataclasses.dataclass(frozen=True)
class ExperimentParams(Section):
    """The paper's experiment (docs/experiment.md)."""

    arenas: tuple[str, ...] = param(("easy", "graph", "maze"), "target arenas: names or .arena files")
    methods: tuple[str, ...] = param(METHODS, "methods run in every arena", choices=METHODS)
    runs: int = param(15, "independent runs per (arena, method)", lo=1)
    epochs: int = param(2000, "epochs per run; the robot restarts at the start pose each epoch", lo=1)
    snapshot_epoch: int = param(0, "the early visit map of Fig. 3 is taken after this many epochs; "
                                "0 means a quarter of the epochs (the paper's 500 of 2,000)", lo=0)
    phase1_runs: str = param("shared", "one phase 1 shared by every run of an arena, or one seeded phase 1 per run",
                             choices=("shared", "per_run"))
    measure: str = param("footprint", "what p1 and p2 count: squares the disk covers in an epoch, squares its centre "
                         "enters in an epoch, squares covered since the run began (read at each epoch's end; run: p2 "
                         "covered twice, run_epochs: p2 covered in two epochs), or squares the centre entered since "
                         "the run began", choices=("footprint", "centre", "run", "run_epochs", "run_centre"))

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

    # ---- dotted names

    def check(self) -> None:
        try:
            parse_target(self.clusters.target).check_windows(self.phase2.lam, self.phase2.mu)
        except ValueError as e:
            raise ValueError(f"config fields 'phase2.lam', 'phase2.mu': {e}") from None

    def get(self, name: str):
        """The value of a field by its dotted name (``phase2.alpha``, ``seed``)."""
        section, field = _split(name)
        return getattr(getattr(self, section), field) if section else getattr(self, field)

    def with_values(self, values: dict) -> "Config":
        """A copy with fields set by dotted name; ValueError on an unknown name or a bad value."""
        top: dict = {}
        per: dict[str, dict] = {}
        for name, value in values.items():
            section, field = _split(name)
            if section:
                per.setdefault(section, {})[field] = value
            else:
                top[field] = value
        changes = dict(top)
        for section, fields in per.items():
            changes[section] = dataclasses.replace(getattr(self, section), **fields)
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Every field by dotted name, in declaration order (lists for tuples)."""
        return {name: (list(v) if isinstance(v, tuple) else v) for name, _, v in walk(self)}

    def diff(self, other: "Config") -> list[str]:
        """Dotted names of the fields whose values differ."""
        a, b = self.to_dict(), other.to_dict()
        return [k for k in a if a[k] != b[k]]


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


_TOP_FIELDS = [f.name for f in dataclasses.fields(Config) if f.name not in SECTIONS]


def walk(config: Config | None = None):
    """Yields (dotted name, Spec, value) of every field, in declaration order (defaults when config is None)."""
    config = config if config is not None else Config()
    for f in dataclasses.fields(Config):
        if f.name in SECTIONS:
            section = getattr(config, f.name)
            for g in dataclasses.fields(section):
                yield f"{f.name}.{g.name}", g.metadata["spec"], getattr(section, g.name)
        else:
            yield f.name, f.metadata["spec"], getattr(config, f.name)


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


# ---------------------------------------------------------------- presets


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
                "clusters.eps_motor", "clusters.target", "clusters.kmeans_input", "phase1.entropy", "phase1.eval_epochs", "phase1.reevaluate_parents",
                "phase1.start_jitter_m", "phase1.start_jitter_rad", "phase2.babble_test", "phase2.babble_threshold",
                "phase2.motor_vector", "phase2.lam", "phase2.mu", "phase2.alpha", "experiment.phase1_runs",
                "experiment.measure")

#: the reading every command runs unless ``--reading`` or ``--config`` says otherwise
DEFAULT_READING = "second"

#: named readings of the paper: a value for every open choice. ``first`` is the project's first reading, under
#: which the results before the fidelity screen were made; it reruns them byte for byte.
READINGS: dict[str, dict] = {
    "first": {"sim.ir_table": "webots2022", "sim.contact": "slide", "sim.wall_friction": 1.0,
              "clusters.sensor_space": "raw", "clusters.eps_sensor": 450.0, "clusters.eps_motor": 150.0,
              "clusters.target": "host", "clusters.kmeans_input": "vectors", "phase1.entropy": "pairs", "phase1.eval_epochs": 1, "phase1.reevaluate_parents": False,
              "phase1.start_jitter_m": 0.0, "phase1.start_jitter_rad": 0.0, "phase2.babble_test": "all_below",
              "phase2.babble_threshold": 0, "phase2.motor_vector": "redraw", "phase2.lam": 500, "phase2.mu": 60,
              "phase2.alpha": 0.5, "experiment.phase1_runs": "shared", "experiment.measure": "footprint"},
}
#: ``second``: the reading the fidelity screen chose by its rule (docs/fidelity.md): the first reading with the sensor
#: epsilon doubled to 900 raw units and the discretisation capped at the e-puck2's 24 x 12 clusters
READINGS["second"] = {**READINGS["first"], "clusters.eps_sensor": 900.0, "clusters.target": "epuck2"}


# ---------------------------------------------------------------- TOML


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (tuple, list)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    s = str(v).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{s}"'


def to_toml(config: Config, *, title: str = "", facts: dict | None = None) -> str:
    """The whole tree as TOML, one table per section, each field with its meaning as a comment;
    ``facts`` (not parameters: arena hashes, cluster counts) go to a ``[run]`` table."""
    lines = [f"# {TOML_FORMAT}" + (f": {title}" if title else ""),
             "# every field of the run; `--config` on this file reruns it"]
    current = None
    for name, spec, value in walk(config):
        section, field = _split(name)
        if section != current:
            if section:
                lines += ["", f"[{section}]"]
            current = section
        comment = spec.doc + (f" ({spec.unit})" if spec.unit else "")
        lines.append(f"{field} = {_toml_value(value)}  # {comment}")
    if facts:
        lines += ["", f"[{FACTS_TABLE}]", "# facts of the run, not parameters"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in facts.items()]
    return "\n".join(lines) + "\n"


def from_toml_text(text: str, *, source: str = "<string>") -> Config:
    """A Config from TOML text; ValueError naming the source and the table or key at fault."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML: {e}") from None
    values = {}
    for key, value in data.items():
        if key == FACTS_TABLE:
            continue
        if key in SECTIONS:
            if not isinstance(value, dict):
                raise ValueError(f"{source}: '{key}' must be a table [{key}]")
            known = _field_names(SECTIONS[key])
            for k, v in value.items():
                if k not in known:
                    raise ValueError(f"{source}: unknown key '{k}' in [{key}] (keys: {', '.join(known)})")
                values[f"{key}.{k}"] = v
        elif key in _TOP_FIELDS:
            values[key] = value
        else:
            raise ValueError(f"{source}: unknown key or table '{key}' (tables: {', '.join(SECTIONS)}, {FACTS_TABLE})")
    try:
        return Config().with_values(values)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def read_toml(path) -> Config:
    """The Config of a config.toml (FileNotFoundError / ValueError naming the file)."""
    path = Path(path)
    if path.is_dir():
        path = path / "config.toml"
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such config file") from None
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text file") from None
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror}") from None
    return from_toml_text(text, source=str(path))


def read_facts(path) -> dict:
    """The ``[run]`` facts table of a config.toml ({} if none)."""
    with open(path, "rb") as f:
        return dict(tomllib.load(f).get(FACTS_TABLE, {}))


# ---------------------------------------------------------------- command line


def flag(name: str) -> str:
    """The command-line flag of a field: its last part, dashed (``phase2.alpha`` → ``--alpha``)."""
    return "--" + name.rsplit(".", 1)[-1].replace("_", "-")


def help_text(name: str, default) -> str:
    spec = field_spec(name)
    bits = [spec.doc]
    if spec.unit:
        bits.append(spec.unit)
    rng = spec.range_text()
    if rng and spec.choices is None:
        bits.append(rng)
    if spec.choices is not None and field_kind(name) is not str:
        bits.append("each " + rng)
    shown = ",".join(default) if isinstance(default, tuple) else default
    return f"{'; '.join(bits)} (default: {shown})".replace("%", "%%")


def add_flags(parser, names, *, defaults: Config | None = None) -> None:
    """Adds the flags of the given fields to an argparse parser; each sets its field only when given."""
    import argparse

    defaults = defaults or Config()
    groups: dict[str, object] = {}
    for name in names:
        section = _split(name)[0]
        if section not in groups:
            doc = (SECTIONS[section].__doc__ or "").strip().rstrip(".") if section else "the run as a whole"
            groups[section] = parser.add_argument_group(f"{section or 'top'}: {doc}" if section else doc)
        group = groups[section]
        kind = field_kind(name)
        spec = field_spec(name)
        kw = {"dest": "field:" + name, "default": argparse.SUPPRESS, "help": help_text(name, defaults.get(name)),
              "metavar": name.rsplit(".", 1)[-1].upper()}
        if kind is bool:
            kw.pop("metavar")
            group.add_argument(flag(name), action=argparse.BooleanOptionalAction, **kw)
            continue
        if kind is str and spec.choices is not None:
            kw["choices"] = spec.choices
            kw.pop("metavar")
        kw["type"] = lambda text, _n=name: _arg_value(_n, text)
        group.add_argument(flag(name), **kw)


def _arg_value(name: str, text: str):
    import argparse

    try:
        return parse_value(name, text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def flag_values(args) -> dict:
    """The fields set by flags of parsed arguments, by dotted name."""
    return {k[len("field:"):]: v for k, v in vars(args).items() if k.startswith("field:")}


def section_fields(*sections: str, top: bool = True) -> list[str]:
    """Dotted names of every field of the given sections (and the top-level fields)."""
    out = list(_TOP_FIELDS) if top else []
    for s in sections:
        out += [f"{s}.{n}" for n in _field_names(SECTIONS[s])]
    return out


def add_config_flag(parser) -> None:
    parser.add_argument("--config", metavar="FILE",
                        help="start from the tree in FILE (a run folder's config.toml, or the folder); flags override it")
    parser.add_argument("--reading", choices=tuple(READINGS), default=None,
                        help="set every open modelling choice as a named reading does (docs/fidelity.md; default: "
                        f"{DEFAULT_READING}, or none on a --config file); flags override it")


def config_from_args(args, base: Config) -> Config:
    """The tree of ``--config`` when given (a whole tree: no reading is applied to it unless ``--reading`` names
    one), otherwise ``base`` with the named ``--reading`` or the default reading; then the fields the flags set."""
    return base_of_args(args, base).with_values(flag_values(args))


def base_of_args(args, base: Config) -> Config:
    """What the flags apply to: the ``--config`` file's tree, or ``base`` under ``--reading`` (default: the
    default reading)."""
    reading = getattr(args, "reading", None)
    if getattr(args, "config", None):
        return with_reading(read_toml(args.config), reading)
    return with_reading(base, reading or DEFAULT_READING)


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
