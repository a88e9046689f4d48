"""Mutation testing of the Python modules that compute reported numbers, with cosmic-ray, against the fast suite.

Run by ``make mutate`` with the Python of a virtual environment that has cosmic-ray;
the tests run with the project's .venv. What it does:

1. copies the package as installed in .venv (with its compiled core) to
   build/mutate/site/, which the tests import first (PYTHONPATH), so that a
   mutant never touches the source tree or the installed package;
2. per module, has cosmic-ray list every mutant of the operators below
   (``cosmic-ray init``, a session in build/mutate/), and runs the module's own
   fast tests on each (``-x``: the first failure kills it), each mutant in a
   fork of one process that imported the libraries once (fork_runner.py);
3. runs every mutant that survived them, but those equivalent.toml lists as
   equivalent, against the whole fast suite (``pytest -m "not slow"``, as
   ``make check`` does);
4. writes build/mutate/python.md: each module's score (killed of the mutants
   tested, those equivalent.toml lists as equivalent left out), how many of
   its mutants have not run yet, and every other survivor with its diff; exits
   1 when a module scores below 90 % or has mutants not yet run. A module
   the run leaves out (not among ``--modules``) keeps its row and survivors
   from the recorded report, docs/results/mutate-python.md, its name marked
   "(DAY, earlier run)" with the day that report was committed.
   ``--no-run`` writes it from the sessions as they are, running no mutant.

A mutant whose tests run past the timeout has no verdict (on a loaded machine
a timeout says nothing of the mutant): it is left pending, ``--resume`` runs
it again, and the script exits 1.

The operators are cosmic-ray's core set, with a binary operator replaced by
+, -, * and / only (selective mutation: the bitwise, shift, floor-division,
modulo and power replacements of an arithmetic operator fail at once on the
floats these modules compute, or repeat the four). Left out: the functions
that draw figures (layout constants, colours, sizes: no reported number), and
annotations, which these modules never evaluate (``from __future__ import
annotations``).
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import re
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import cosmic_ray.plugins
from cosmic_ray.mutating import _make_diff, mutate_code
from cosmic_ray.work_db import WorkDB, use_db
from cosmic_ray.work_item import TestOutcome, WorkerOutcome, WorkResult

from recorded import recorded_rows

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "build" / "mutate"
SITE = OUT / "site"
VENV_PYTHON = ROOT / ".venv" / "bin" / "python"
PYTEST = ["-q", "-p", "no:cacheprovider", "-m", "not slow", "-o", "addopts=", "-x"]

#: the modules mutated (as paths in the package), and the fast tests each is tried against first
MODULES = {
    "experiment/report.py": ["test_experiment_table1.py", "test_modules.py"],
    "experiment/stats.py": ["test_experiment_stats.py", "test_experiment_table1.py", "test_modules.py"],
    "phase2/discretise.py": ["test_experiment_discretise.py", "test_sensor_space.py", "test_target.py",
                                 "test_modules.py"],
    "target.py": ["test_target.py", "test_experiment_discretise.py", "test_tables.py", "test_params.py"],
    "evolution/fitness.py": ["test_fitness.py", "test_evolution_strategies.py", "test_sensor_space.py", "test_modules.py"],
    "params/readings.py": ["test_default_reading.py", "test_params.py"],
    "experiment/mechanism.py": ["test_experiment_mechanism.py", "test_experiment_table1.py"],
    "experiment/layout.py": ["test_experiment_layout.py", "test_experiment_wiring.py", "test_experiment_table1.py",
                             "test_tables.py"],
    "experiment/plan.py": ["test_experiment_plan.py", "test_experiment_wiring.py", "test_experiment_reproduce.py",
                           "test_default_reading.py"],
    "experiment/one_run.py": ["test_experiment_one_run.py", "test_experiment_wiring.py", "test_experiment_reproduce.py",
                              "test_default_reading.py"],
    "experiment/schedule.py": ["test_experiment_schedule.py", "test_experiment_wiring.py", "test_experiment_reproduce.py",
                               "test_default_reading.py"],
    "experiment/results.py": ["test_experiment_results.py", "test_experiment_wiring.py", "test_experiment_reproduce.py",
                              "test_default_reading.py"],
    "evolution/es.py": ["test_evolution_strategies.py", "test_evolution_run.py"],
    "evolution/cmaes.py": ["test_evolution_strategies.py", "test_evolution_run.py"],
    "evolution/archive.py": ["test_evolution_archive.py", "test_evolution_run.py", "test_experiment_discretise.py",
                             "test_readback.py"],
}
#: functions that compute no reported number: they draw the figures
NOT_MUTATED = {"experiment/report.py": {"fig2", "fig2_figure", "fig3", "fig3_figure", "_arena_of"}}
#: the operators tried: cosmic-ray's core set, a binary operator replaced by + - * / only
OPERATORS = re.compile(r"core/(?!ReplaceBinaryOperator)|core/ReplaceBinaryOperator_\w+_(Add|Sub|Mul|Div)$")
#: the survivors shown to be equivalent to the original (each with its reason)
EQUIVALENT = Path(__file__).with_name("equivalent.toml")
#: the report as recorded (make record-mutate): a module this run leaves out keeps its rows from it
RECORDED = ROOT / "docs" / "results" / "mutate-python.md"
#: the lowest score a module may have, killed of the mutants tested that are not equivalent
THRESHOLD = 0.90
#: seconds one test run may take before its mutant counts as killed (a mutant that loops)
TIMEOUT = 300.0


def copy_package() -> None:
    """The installed package, compiled core included, to build/mutate/site/evite, compiled to bytecode checked by
    the source's hash (not its time: a mutant written within the second of its .pyc would be read from the cache)."""
    where = subprocess.run([str(VENV_PYTHON), "-c", "import evite, os; print(os.path.dirname(evite.__file__))"],
                           capture_output=True, text=True, check=True, cwd="/").stdout.strip()
    shutil.rmtree(SITE, ignore_errors=True)
    shutil.copytree(where, SITE / "evite", ignore=shutil.ignore_patterns("__pycache__"))
    subprocess.run([str(VENV_PYTHON), "-m", "compileall", "-q", "--invalidation-mode", "checked-hash", str(SITE)],
                   check=True)


class Runner:
    """fork_runner.py with the project's Python, running pytest with the given arguments on one mutant a call."""

    def __init__(self, tests: list[str]):
        env = {**os.environ, "PYTHONPATH": str(SITE), "PYTHONDONTWRITEBYTECODE": "1"}
        self.proc = subprocess.Popen([str(VENV_PYTHON), str(Path(__file__).with_name("fork_runner.py")), *PYTEST,
                                      *tests], cwd=ROOT, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True)

    def verdict(self, path: Path, source: str, timeout: float = TIMEOUT) -> str | None:
        """The tests' verdict on the source: "killed" (a test failed, or the process crashed), "survived", or "did
        not run" (a collection error, pytest's internal or usage error, no test: not a test's verdict, so none);
        None when they ran past the timeout (no verdict: on a loaded machine a timeout says nothing of the mutant)."""
        self.proc.stdin.write(json.dumps({"path": str(path), "source": source, "timeout": timeout}) + "\n")
        self.proc.stdin.flush()
        answer = json.loads(self.proc.stdout.readline())
        if answer["timeout"]:
            return None
        status = answer["status"]
        return "survived" if status == 0 else "killed" if status == 1 or status < 0 else "did not run"

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def annotation_spans(path: Path) -> set[tuple[int, int, int]]:
    """(line, first column, last column) of the annotations of a module that postpones them (``from __future__
    import annotations``): never evaluated, so that a mutant there is equivalent."""
    tree = ast.parse(path.read_text())
    if not any(isinstance(n, ast.ImportFrom) and n.module == "__future__" and any(a.name == "annotations" for a in n.names)
               for n in tree.body):
        return set()
    spans = set()
    for node in ast.walk(tree):
        found = []
        if isinstance(node, ast.arg) and node.annotation is not None:
            found.append(node.annotation)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.returns is not None:
            found.append(node.returns)
        elif isinstance(node, ast.AnnAssign):
            found.append(node.annotation)
        for a in found:
            for line in range(a.lineno, a.end_lineno + 1):
                spans.add((line, a.col_offset if line == a.lineno else 0,
                           a.end_col_offset if line == a.end_lineno else 10 ** 6))
    return spans


def init_session(module: str, session: Path) -> None:
    """A new cosmic-ray session of the module's mutants, those left out marked as skipped."""
    session.unlink(missing_ok=True)
    cfg = session.with_suffix(".toml")
    cfg.write_text(f'[cosmic-ray]\nmodule-path = "{SITE / "evite" / module}"\ntimeout = {TIMEOUT}\n'
                   'excluded-modules = []\ntest-command = "unused: fork_runner.py runs the tests"\n'
                   '[cosmic-ray.distributor]\nname = "local"\n')
    subprocess.run([str(Path(sys.executable).parent / "cosmic-ray"), "init", str(cfg), str(session)], check=True)
    left_out = NOT_MUTATED.get(module, set())
    annotations = annotation_spans(SITE / "evite" / module)
    with use_db(str(session), WorkDB.Mode.open) as db:
        for item in list(db.pending_work_items):
            (m,) = item.mutations
            line, col = m.start_pos
            if (not OPERATORS.match(m.operator_name) or m.definition_name in left_out
                    or any(line == a and first <= col < last for a, first, last in annotations)):
                db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED, output="left out"))


def mutant_source(m) -> str | None:
    operator = cosmic_ray.plugins.get_operator(m.operator_name)(**(m.operator_args or {}))
    return mutate_code(Path(m.module_path).read_text(), operator, m.occurrence)


def run_session(session: Path, runner: Runner, *, again: bool) -> int:
    """Runs the session's pending mutants (with ``again``, also those that survived before); a mutant whose tests
    ran past the timeout is left pending, for ``--resume`` to run again. Returns how many were."""
    timed_out = 0
    with use_db(str(session), WorkDB.Mode.open) as db:
        done = dict(db.results)
        todo = [item for item in db.work_items
                if item.job_id not in done or (again and done[item.job_id].test_outcome == TestOutcome.SURVIVED)]
        for item in todo:
            (m,) = item.mutations
            original = Path(m.module_path).read_text()
            source = mutant_source(m)
            if source is None:
                db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.NO_TEST))
                continue
            verdict = runner.verdict(Path(m.module_path), source)
            if verdict is None:
                timed_out += 1
                continue
            # a mutant whose tests did not run is "incompetent" in cosmic-ray's words: no verdict, left out
            outcome = {"killed": TestOutcome.KILLED, "survived": TestOutcome.SURVIVED}.get(verdict,
                                                                                          TestOutcome.INCOMPETENT)
            diff = "\n".join(_make_diff(original, source, m.module_path))
            db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.NORMAL, test_outcome=outcome, diff=diff))
    return timed_out


def results(session: Path) -> list[tuple]:
    """(mutation, result) of every mutant tested."""
    with use_db(str(session), WorkDB.Mode.open) as db:
        done = dict(db.results)
        return [(item.mutations[0], done[item.job_id]) for item in db.work_items
                if item.job_id in done and done[item.job_id].worker_outcome == WorkerOutcome.NORMAL]


def pending(session: Path) -> int:
    """How many of the session's mutants have no verdict yet (not run, or timed out)."""
    with use_db(str(session), WorkDB.Mode.open) as db:
        done = dict(db.results)
        return sum(item.job_id not in done for item in db.work_items)


def changed_lines(diff: str) -> tuple[str, str]:
    """The lines a mutant replaces and the lines it puts there, stripped (how equivalent.toml names a mutant)."""
    lines = diff.splitlines()
    before = [x[1:].strip() for x in lines if x.startswith("-") and not x.startswith("---")]
    after = [x[1:].strip() for x in lines if x.startswith("+") and not x.startswith("+++")]
    return "\n".join(before), "\n".join(after)


def equivalents() -> tuple[list[dict], list[str]]:
    """The entries of equivalent.toml whose ``relies_on`` holds in the project's .venv (module, line, column,
    operator, the line before and after, the reason), and a line for each entry that it leaves out."""
    entries = tomllib.loads(EQUIVALENT.read_text())["equivalent"] if EQUIVALENT.is_file() else []
    wanted = sorted({k for e in entries for k in e.get("relies_on", {}) if k != "python"})
    probe = ("import importlib.metadata as md, json, platform, sys; "
             "print(json.dumps({'python': platform.python_implementation(), "
             "**{n: md.version(n) for n in sys.argv[1:]}}))")
    have = json.loads(subprocess.run([str(VENV_PYTHON), "-c", probe, *wanted], capture_output=True, text=True,
                                     check=True).stdout)
    kept, left_out = [], []
    for e in entries:
        wrong = {k: v for k, v in e.get("relies_on", {}).items() if have.get(k) != v}
        if wrong:
            left_out.append(f"- {e['module']}:{e['line']}:{e['column']} {e['operator']}: relies on "
                            + ", ".join(f"{k} {v} (here {have.get(k)})" for k, v in wrong.items()))
        else:
            kept.append(e)
    return kept, left_out


def equivalent_entry(entries: list[dict], module: str, m, diff: str) -> dict | None:
    """The entry that names the mutant: by its location and operator, and the lines it changes (an entry that an
    edit moved, or whose line changed, names nothing and is reported)."""
    before, after = changed_lines(diff)
    for e in entries:
        if (e["module"], e["line"], e["column"], e["operator"]) == (module, *m.start_pos, m.operator_name) \
                and (e["before"].strip(), e["after"].strip()) == (before.strip(), after.strip()):
            return e
    return None


def session_of(module: str) -> Path:
    return OUT / (module.replace("/", ".").removesuffix(".py") + ".sqlite")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modules", nargs="+", choices=list(MODULES), default=list(MODULES), metavar="MODULE",
                    help="the modules to mutate (default: all): " + ", ".join(MODULES))
    ap.add_argument("--resume", action="store_true", help="keep the last run's sessions and run what they have not")
    ap.add_argument("--again", action="store_true",
                    help="keep the last run's sessions and try again the mutants that survived too (after new tests)")
    ap.add_argument("--no-run", action="store_true",
                    help="keep the last run's sessions and run none of their mutants: the report of the verdicts they "
                         "hold (a module with mutants not yet run is marked so, and the script exits 1)")
    ap.add_argument("--no-suite", action="store_true",
                    help="leave the survivors of a module's own tests untried against the whole fast suite: they "
                         "count as survivors, so each score is a lower bound (the report says so)")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    copy_package()
    minutes, timed_out = {}, {}
    # each module's mutants against its own tests, the unmutated module first
    for module in args.modules:
        t0 = time.time()
        session = session_of(module)
        if args.no_run:
            if not session.is_file():
                raise SystemExit(f"{module}: no session to report (run make mutate-python first)")
            timed_out[module] = 0
            continue
        if not ((args.again or args.resume) and session.is_file()):
            init_session(module, session)
        runner = Runner([f"tests/python/{t}" for t in MODULES[module]])
        path = SITE / "evite" / module
        if runner.verdict(path, path.read_text()) != "survived":
            raise SystemExit(f"{module}: its tests fail (or run past the timeout) on the unmutated package")
        timed_out[module] = run_session(session, runner, again=args.again)
        runner.close()
        minutes[module] = (time.time() - t0) / 60
        print(f"{module}: {minutes[module]:.0f} min" + (f", {timed_out[module]} timed out" if timed_out[module] else ""),
              flush=True)
    # what survived them, against the whole fast suite
    lines = ["# Mutation testing: the Python modules", "",
             "| module | mutants | not yet run | no verdict | tested | killed | equivalent | survived | score |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    entries, left_out = equivalents()
    used = set()
    suite = Runner([])
    reported, failed = {}, False
    for module in args.modules:
        done = results(session_of(module))
        waiting = pending(session_of(module))
        idle = [(m, r) for m, r in done if r.test_outcome == TestOutcome.INCOMPETENT]
        tested = [(m, r) for m, r in done if r.test_outcome != TestOutcome.INCOMPETENT]
        survived = [(m, r) for m, r in tested if r.test_outcome == TestOutcome.SURVIVED]
        same = []
        for m, r in survived:
            entry = equivalent_entry(entries, module, m, r.diff or "")
            if entry is not None:
                same.append((m, r))
                used.add(id(entry))
        # the survivors of the module's own tests, against the whole fast suite
        verdicts = {id(m): "survived" if args.no_suite else suite.verdict(Path(m.module_path), mutant_source(m),
                                                                          TIMEOUT * 4)
                    for m, r in survived if (m, r) not in same}
        unexplained = [(m, r) for m, r in survived if verdicts.get(id(m)) == "survived"]
        timed_out[module] += sum(v is None for v in verdicts.values())
        idle += [(m, r) for m, r in survived if verdicts.get(id(m)) == "did not run"]
        tested = [(m, r) for m, r in tested if verdicts.get(id(m), "killed") in ("killed", "survived")]
        survived = same + unexplained
        counted = len(tested) - len(same)
        score = 1 - len(unexplained) / counted if counted else 1.0
        failed |= score < THRESHOLD or timed_out[module] > 0 or waiting > 0
        row = (f"| {module} | {len(done) + waiting} | {waiting} | {len(idle)} | {len(tested)} | "
               f"{len(tested) - len(survived)} | {len(same)} | {len(unexplained)} | {100 * score:.1f} % |")
        reported[module] = (row, ["\n".join([f"### {module}:{m.start_pos[0]}:{m.start_pos[1]} ({m.definition_name}), "
                                             f"{m.operator_name}", "", "```diff", (r.diff or "").strip(), "```", ""])
                                  for m, r in unexplained],
                            [f"- {module}:{m.start_pos[0]}:{m.start_pos[1]} ({m.definition_name}), {m.operator_name}"
                             for m, r in idle])
        print(row, flush=True)
    suite.close()
    # a module this run left out keeps the row of the recorded report, marked as an earlier run's
    earlier = recorded_rows(RECORDED, ROOT, MODULES)
    reported = {m: reported.get(m) or earlier[m] for m in MODULES if m in reported or m in earlier}
    lines += [row for row, _, _ in reported.values()]
    survivors_md = [s for _, kept, _ in reported.values() for s in kept]
    no_verdict_md = [s for _, _, kept in reported.values() for s in kept]
    if any(timed_out.values()):
        lines += ["", "Without a verdict, their tests having run past the timeout (``--resume`` runs them again): "
                  + ", ".join(f"{module} {n}" for module, n in timed_out.items() if n) + "."]
    if args.no_suite:
        lines += ["", f"The survivors of {', '.join(args.modules)} against the module's own tests were not tried "
                  "against the whole fast suite (--no-suite): they count as survivors, and each of these scores is a "
                  "lower bound."]
    stale = [e for e in entries if id(e) not in used and e["module"] in args.modules]
    text = "\n".join(
        lines + ["", "## Survivors not listed as equivalent", ""] + (survivors_md or ["None."])
        + ["", "## Without a verdict: the tests did not run (a collection error, pytest's own error)", ""]
        + (no_verdict_md or ["None."])
        + ["", "## Entries of equivalent.toml that name no surviving mutant", ""]
        + ([f"- {e['module']}:{e['line']}:{e['column']} {e['operator']}: `{e['before']}`" for e in stale] or ["None."])
        + ["", "## Entries left out: what they rely on is not what the .venv has", ""] + (left_out or ["None."])
    ) + "\n"
    (OUT / "python.md").write_text(text)
    print(text)
    return 1 if failed or stale or left_out else 0


if __name__ == "__main__":
    sys.exit(main())
