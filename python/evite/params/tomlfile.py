"""The tree as TOML: every run folder's config.toml, which reruns the run."""

from __future__ import annotations

import tomllib
from pathlib import Path

from evite.params import fitness_fields as _fitness
from evite.params import method_fields as _methods
from evite.params.tree import SECTIONS, _TOP_FIELDS, Config, _field_names, _split, absent_values, walk
from evite.readback import BadFile, check_format, quoted

#: the format of the TOML files, written on their first line
TOML_FORMAT = "evite-config-1"
#: a table of facts about a run (arena file, hashes, cluster counts): written beside the tree, never read as parameters
FACTS_TABLE = "run"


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
    for name, items in config.method_params:
        lines += ["", f"[{_methods.PREFIX}.{_methods.toml_key(name)}]",
                  f"# the method {name}: the package it came from, its version, and its parameters"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in items]
    if config.fitness_params:
        lines += ["", f"[{_fitness.PREFIX}]", "# phase 1's fitness: its name, the package it came from, its version, "
                  "and its parameters"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in config.fitness_params]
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
        elif key == _methods.PREFIX:
            values.update(_methods.from_toml(value, source))
        elif key == _fitness.PREFIX:
            values.update(_fitness.from_toml(value, source))
        else:
            raise ValueError(f"{source}: unknown key or table '{key}' (tables: {', '.join(SECTIONS)}, "
                             f"{_methods.PREFIX}, {_fitness.PREFIX}, {FACTS_TABLE})")
    if text.startswith("# evite-config-"):
        # a file evite wrote lists every field it knew: one it does not list did not exist yet, and the run had
        # that field's value of those days (a file of the user's own takes the defaults for what it leaves out)
        values = {**absent_values(), **values}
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


def read_folder_config(path, *, todo: str) -> Config:
    """The config.toml that a tool wrote into its folder, checked to be one: it begins with the format line
    ``# evite-config-1`` (a newer version is refused, naming both) and parses as the tree; ``todo`` says what to do
    about a bad one. A field the file does not list was made after it: it takes its value of those days
    (``Spec.absent``, else its default).

    Raises:
        FileNotFoundError: no such file.
        evite.readback.BadFile: empty, not text, not a config evite wrote, of a newer format, or not a valid tree.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such config file") from None
    except IsADirectoryError:
        raise BadFile(path, "a folder, not a config file", todo) from None
    except OSError as e:
        raise BadFile(path, f"cannot be read: {e.strerror}", todo) from None
    if not data.strip():
        raise BadFile(path, "an empty file, not a config", todo)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise BadFile(path, f"not a config: byte 0x{data[e.start]:02x} at offset {e.start} is not UTF-8 text", todo) from None
    first = text.split("\n", 1)[0]
    if not first.startswith("# evite-config-"):
        raise BadFile(path, f"not a config evite wrote: its first line is {quoted(first)}, not '# {TOML_FORMAT}: ...'",
                      todo)
    check_format(path, first[2:].split(":", 1)[0].strip(), TOML_FORMAT, kind="a config", todo=todo)
    try:
        return from_toml_text(text, source=str(path))
    except ValueError as e:
        raise BadFile(path, str(e).removeprefix(f"{path}: "), todo) from None


def check_listed(path, names, *, todo: str) -> None:
    """Refuses a config.toml (read by :func:`read_folder_config`) that does not list every field of ``names``:
    where a folder's config differs from the one asked for only in fields its file omits, the file is not another
    config but one cut short, or one written before those fields existed.

    Raises:
        evite.readback.BadFile: naming the fields the file lacks.
    """
    with open(path, "rb") as f:
        data = tomllib.load(f)
    listed = set()
    for k, v in data.items():
        if k == _methods.PREFIX and isinstance(v, dict):
            listed |= set(_methods.from_toml(v, str(path)))
        elif k == _fitness.PREFIX and isinstance(v, dict):
            listed |= set(_fitness.from_toml(v, str(path)))
        elif k != FACTS_TABLE:
            listed |= {f"{k}.{f}" for f in v} if isinstance(v, dict) else {k}
    absent = [k for k in names if k not in listed]
    if absent:
        raise BadFile(path, f"lists no {', '.join(absent)}: cut short, or written by an older evite", todo)


def read_facts(path) -> dict:
    """The ``[run]`` facts table of a config.toml ({} if none)."""
    with open(path, "rb") as f:
        return dict(tomllib.load(f).get(FACTS_TABLE, {}))

