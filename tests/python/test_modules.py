"""The package's modules: no import loops (a module never imports, at any depth and in any function, a module that
imports it back), and names that do not collide with each other or with the standard library's."""

import ast
import sys
from pathlib import Path

import evite

PACKAGE = Path(evite.__file__).parent


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports() -> dict[str, set[str]]:
    """Each module of the package and the modules of the package it imports (a ``from evite.x import y`` of a
    module y names evite.x.y; of anything else, evite.x), wherever in the file the import stands."""
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py") if p.name != "__main__.py"}
    graph = {}
    for name, path in modules.items():
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names if a.name in modules}
            elif isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "evite":
                for a in node.names:
                    full = f"{node.module}.{a.name}"
                    found.add(full if full in modules else node.module)
        graph[name] = {m for m in found if m in modules and m != name}
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(m):
        state[m] = 1
        path.append(m)
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                return path[path.index(n):] + [n]
            if n not in state and (found := visit(n)):
                return found
        state[m] = 2
        path.pop()
        return None

    for m in sorted(graph):
        if m not in state and (found := visit(m)):
            return found
    return None


def test_no_module_imports_a_module_that_imports_it_back():
    graph = _imports()
    # a package's __init__ that gathers its modules' names is imported first by them: it is no loop
    graph = {m: {n for n in deps if not m.startswith(n + ".")} for m, deps in graph.items()}
    assert "evite.cli" in graph and "evite.evolution.cli" in graph
    assert _cycle(graph) is None, " -> ".join(_cycle(graph))


def test_the_loop_check_finds_a_loop():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_no_two_modules_share_a_name_and_none_is_named_as_the_standard_library():
    # each package's command line is its cli module (evite.cli, evite.evolution.cli, evite.experiment.cli), the one
    # name that stands for the same role in every package
    stems = [p.stem for p in PACKAGE.rglob("*.py") if p.stem not in ("__init__", "__main__", "cli")]
    assert len(stems) == len(set(stems)), sorted(s for s in stems if stems.count(s) > 1)
    clashing = sorted(set(stems) & set(sys.stdlib_module_names))
    assert not clashing, clashing


#: the functions that compute reported numbers, and the options each takes by keyword only (a call cannot pass an
#: option where a sample or an array belongs)
KEYWORD_ONLY = {
    "evite.experiment.report.stats_markdown": ("steps",),
    "evite.experiment.report.write_all": ("early_epoch", "arenas", "steps"),
    "evite.experiment.stats.mann_whitney": ("name_a", "name_b"),
    "evite.phase2.discretise.best_kmeans": ("restarts", "seed", "progress", "executor", "point"),
    "evite.phase2.discretise.discretise": ("eps_sensor", "eps_motor", "restarts", "seed", "max_sensor_clusters",
                                               "max_motor_clusters", "sensor_space", "ir_table", "target",
                                               "kmeans_input", "progress", "executor", "point"),
    "evite.phase2.discretise.ensure_discretisation": ("progress", "executor"),
    "evite.phase2.discretise.load_discretisation": ("config",),
    "evite.evolution.fitness.SensorimotorFitness": ("eps_sensor", "eps_motor", "sensor_space", "ir_table", "entropy",
                                                   "clusters"),
}


def test_the_options_of_what_computes_reported_numbers_are_keyword_only():
    import importlib
    import inspect

    for name, options in KEYWORD_ONLY.items():
        module, attr = name.rsplit(".", 1)
        params = inspect.signature(getattr(importlib.import_module(module), attr)).parameters.values()
        assert tuple(p.name for p in params if p.kind is p.KEYWORD_ONLY) == options, name
