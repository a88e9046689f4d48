"""The configuration of a phase-1 evolution run, and where arenas are found."""

from __future__ import annotations

import dataclasses
import hashlib
import tomllib
from pathlib import Path

from evite import _core
from evite.io import write_text

#: Default motor ε, in steps/s (Euclidean, on (left, right) wheel speeds).
#: SPEC §5 asks for a value that puts the number of motor clusters n_a of an
#: archive K between 8 and 32; docs/evolution.md gives the calibration.
DEFAULT_EPS_MOTOR = 150.0

#: Default sensor ε, raw IR units (the paper's 450; SPEC §5).
DEFAULT_EPS_SENSOR = 450.0

ALGOS = ("es", "cmaes")

_SCORE = _core.defaults()["score"]
_ROLLOUT = _core.defaults()["rollout"]


@dataclasses.dataclass(frozen=True)
class EvolutionConfig:
    """Everything that decides the result of a phase-1 run (SPEC §4).

    How the run is executed (executor, workers) is not part of it: the same
    config gives the same result on any executor.

    Attributes:
        arena: arena name (``easy``, ``graph``, ``maze``) or path to an ``.arena`` file.
        generations: populations evaluated, generation 0 included.
        algo: ``es`` for the (μ+λ)-ES, ``cmaes`` for CMA-ES.
        seed: the run seed; every random draw derives from it.
        mu: parents kept by the ES, and the number of best genomes saved.
        lam: genomes evaluated per generation (λ).
        eval_epochs: epochs per evaluation; the fitness is their mean entropy.
        steps: control steps per epoch (32 ms each).
        eps_sensor: sensor ε, in the units of the sensor space.
        eps_motor: motor ε, steps/s.
        sensor_space: the space the fitness clusters sensor vectors in: ``raw``,
            ``distance`` (linear in the distance the IR table's curve gives) or ``log``.
        ir_table: the IR lookup table of the worlds (``webots2022``, with its noise, or the
            noise-free ``webots6``); the ``distance`` sensor space inverts it too.
        contact: how the robot meets walls: ``slide`` (frictionless), ``grip`` (wheels that
            cannot slip sideways) or ``friction``.
        wall_friction: the friction coefficient of walls and body under ``friction``.
        start_jitter_m, start_jitter_rad: stds of the start position (m) and heading (rad)
            offsets of each evaluation epoch (0: the arena's start pose); the archive's re-runs
            start at the start pose, as phase 2 does.
        reevaluate_parents: the ES rolls its parents out again each generation, with fresh
            seeds, instead of keeping their old fitness (``es`` only).
        entropy: what the fitness's entropy is taken over: ``pairs`` of (sensor, motor)
            clusters, ``sensor`` clusters alone, or ``sum`` of the two entropies.
        motor_noise: std of each wheel speed, fraction of the command.
        ir_noise_scale: multiplies the IR lookup table's noise fractions.
        init_scale: std of the weights of generation 0 (CMA-ES: its σ0).
        sigma0: the ES's initial mutation step size.
        archive_epochs: epochs each of the μ best is re-run for the archive K.
    """

    arena: str = "easy"
    generations: int = 200
    algo: str = "es"
    seed: int = 0
    mu: int = 5
    lam: int = 20
    eval_epochs: int = 1
    steps: int = 2000
    eps_sensor: float = DEFAULT_EPS_SENSOR
    eps_motor: float = DEFAULT_EPS_MOTOR
    sensor_space: str = _SCORE["sensor_space"]
    entropy: str = _SCORE["entropy"]
    ir_table: str = _SCORE["ir_table"]
    contact: str = _ROLLOUT["contact"]
    wall_friction: float = _ROLLOUT["wall_friction"]
    start_jitter_m: float = _ROLLOUT["start_jitter_m"]
    start_jitter_rad: float = _ROLLOUT["start_jitter_rad"]
    reevaluate_parents: bool = False
    motor_noise: float = 0.05
    ir_noise_scale: float = 1.0
    init_scale: float = 1.0
    sigma0: float = 0.5
    archive_epochs: int = 10

    def __post_init__(self) -> None:
        def need(cond: bool, field: str, what: str) -> None:
            if not cond:
                raise ValueError(f"config field '{field}' {what}, got {getattr(self, field)!r}")

        for name in ("generations", "seed", "mu", "lam", "eval_epochs", "steps", "archive_epochs"):
            need(isinstance(getattr(self, name), int) and not isinstance(getattr(self, name), bool), name,
                 "must be an integer")
        need(self.generations >= 1, "generations", "must be >= 1")
        need(self.algo in ALGOS, "algo", f"must be one of {', '.join(ALGOS)}")
        need(0 <= self.seed < 2**63, "seed", "must be in [0, 2**63)")
        need(self.mu >= 1, "mu", "must be >= 1")
        need(self.lam >= 2, "lam", "must be >= 2")
        need(self.mu <= self.lam, "mu", f"must be <= lam ({self.lam})")
        need(self.eval_epochs >= 1, "eval_epochs", "must be >= 1")
        need(self.steps >= 1, "steps", "must be >= 1")
        need(self.archive_epochs >= 1, "archive_epochs", "must be >= 1")
        for name in ("eps_sensor", "eps_motor", "init_scale", "sigma0"):
            v = getattr(self, name)
            need(isinstance(v, (int, float)) and v > 0 and v < float("inf"), name, "must be a number > 0")
        need(isinstance(self.reevaluate_parents, bool), "reevaluate_parents", "must be true or false")
        need(not self.reevaluate_parents or self.algo == "es", "reevaluate_parents", "needs algo = \"es\"")
        for name in ("motor_noise", "ir_noise_scale", "wall_friction", "start_jitter_m", "start_jitter_rad"):
            v = getattr(self, name)
            need(isinstance(v, (int, float)) and v >= 0 and v < float("inf"), name, "must be a number >= 0")
        for name in ("sensor_space", "entropy", "ir_table", "contact"):
            accepted = _core.OPTIONS[name]
            need(getattr(self, name) in accepted, name, f"must be one of {', '.join(accepted)}")
        if not isinstance(self.arena, str) or not self.arena:
            raise ValueError("config field 'arena' must be a non-empty string")

    def to_dict(self) -> dict:
        """The fields as a plain dict (floats as floats)."""
        d = dataclasses.asdict(self)
        for f in dataclasses.fields(self):
            if f.type in ("float", float):
                d[f.name] = float(d[f.name])
        return d

    def replace(self, **changes) -> "EvolutionConfig":
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_dict(cls, d: dict, *, source: str = "<dict>") -> "EvolutionConfig":
        """Builds a config, refusing unknown keys with the source named."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"{source}: unknown config key(s): {', '.join(unknown)}")
        floats = {f.name for f in dataclasses.fields(cls) if f.type in ("float", float)}
        d = {k: (float(v) if k in floats and isinstance(v, int) and not isinstance(v, bool) else v) for k, v in d.items()}
        try:
            return cls(**d)
        except ValueError as e:
            raise ValueError(f"{source}: {e}") from None


def write_config_toml(config: EvolutionConfig, path: Path, *, extra: dict | None = None) -> None:
    """Writes the config as a flat TOML table ``[evolution]`` (and ``[arena]`` facts if given)."""
    lines = ["# evite phase-1 evolution run (SPEC §4)", "[evolution]"]
    for key, value in config.to_dict().items():
        lines.append(f"{key} = {_toml_value(value)}")
    if extra:
        lines.append("")
        lines.append("[run]")
        for key, value in extra.items():
            lines.append(f"{key} = {_toml_value(value)}")
    write_text(path, "\n".join(lines) + "\n")


def read_config_toml(path: Path) -> EvolutionConfig:
    """Reads the ``[evolution]`` table written by write_config_toml."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such config file") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not valid TOML: {e}") from None
    if "evolution" not in data:
        raise ValueError(f"{path}: missing table [evolution]")
    return EvolutionConfig.from_dict(data["evolution"], source=str(path))


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    s = str(v).replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


def resolve_arena(arena: str) -> Path:
    """The file of an arena given by name or path (``evite.arenas.arena_path``).

    Raises:
        ValueError: the name is not a file and no ``NAME.arena`` is found.
    """
    from evite.arenas import arena_path

    try:
        return arena_path(arena).resolve()
    except FileNotFoundError as e:
        raise ValueError(str(e)) from None


def arena_text(arena: str) -> tuple[str, str, str]:
    """(source path, file text, SHA-256 of the text) of an arena name or path."""
    path = resolve_arena(arena)
    text = path.read_text()
    return str(path), text, hashlib.sha256(text.encode()).hexdigest()
