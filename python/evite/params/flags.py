"""The command line: one flag per field of the tree, ``--config`` and ``--reading``."""

from __future__ import annotations

import argparse

from evite.params.readings import READING_NAMES, with_reading
from evite.params.tomlfile import read_toml
from evite.params.tree import SECTIONS, _TOP_FIELDS, Config, _field_names, _split, field_kind, field_spec, parse_value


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
    try:
        return parse_value(name, text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def add_method_param_flag(parser) -> None:
    """``--method-param NAME.KEY=VALUE``: a plug-in method's parameter (the field ``method.NAME.KEY``), repeatable."""
    def field(text: str):
        name, eq, value = text.partition("=")
        if not eq or "." not in name:
            raise argparse.ArgumentTypeError(f"expected NAME.KEY=VALUE (a method's parameter), got {text!r}")
        return f"method.{name.strip()}", value

    parser.add_argument("--method-param", dest="method_params", action="append", type=field, default=[],
                        metavar="NAME.KEY=VALUE", help="a parameter of a plug-in method of --methods (repeatable; "
                        "evite methods lists each method's parameters and defaults)")


def add_fitness_flags(parser) -> None:
    """``--phase1-fitness NAME`` (phase 1's fitness: an entropy variant, which sets phase1.entropy, or another
    fitness of the evite.fitness group, the field ``fitness.name``) and ``--fitness-param KEY=VALUE`` (its parameter
    ``fitness.KEY``, repeatable)."""
    def field(text: str):
        key, eq, value = text.partition("=")
        if not eq or not key.strip() or "." in key:
            raise argparse.ArgumentTypeError(f"expected KEY=VALUE (a parameter of phase 1's fitness), got {text!r}")
        return f"fitness.{key.strip()}", value

    parser.add_argument("--phase1-fitness", dest="fitness_name", default=None, metavar="NAME",
                        help="phase 1's fitness: an entropy variant of phase1.entropy (pairs, sensor, sum), novelty, "
                        "or another of the evite.fitness group or package.module:Factory (docs/evolution.md)")
    parser.add_argument("--fitness-param", dest="fitness_params", action="append", type=field, default=[],
                        metavar="KEY=VALUE", help="a parameter of phase 1's fitness (repeatable)")


def flag_values(args) -> dict:
    """The fields set by flags of parsed arguments, by dotted name."""
    values = {k[len("field:"):]: v for k, v in vars(args).items() if k.startswith("field:")}
    if getattr(args, "fitness_name", None):
        values["fitness.name"] = args.fitness_name
    plugins = [*(getattr(args, "method_params", None) or []), *(getattr(args, "fitness_params", None) or [])]
    return {**values, **dict(plugins)}


def section_fields(*sections: str, top: bool = True) -> list[str]:
    """Dotted names of every field of the given sections (and the top-level fields)."""
    out = list(_TOP_FIELDS) if top else []
    for s in sections:
        out += [f"{s}.{n}" for n in _field_names(SECTIONS[s])]
    return out


def add_config_flag(parser) -> None:
    parser.add_argument("--config", metavar="FILE",
                        help="start from the tree in FILE (a run folder's config.toml, or the folder); flags override it")
    parser.add_argument("--reading", choices=READING_NAMES, default=None,
                        help="set every open modelling choice as a named reading does (docs/fidelity.md; without it "
                        "the defaults, which are the chosen reading, or the --config file's values); flags override it")


def config_from_args(args, base: Config) -> Config:
    """The tree of ``--config`` when given (a whole tree: no reading is applied to it unless ``--reading`` names
    one), otherwise ``base`` under the named ``--reading`` (if any); then the fields the flags set."""
    return base_of_args(args, base).with_values(flag_values(args))


def base_of_args(args, base: Config) -> Config:
    """What the flags apply to: the ``--config`` file's tree, or ``base``, under ``--reading`` when given."""
    reading = getattr(args, "reading", None)
    return with_reading(read_toml(args.config) if getattr(args, "config", None) else base, reading)


