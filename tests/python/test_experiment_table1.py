"""Table 1, stats.md and measures.md of hand-made run files, against a recomputation of their own.

The run files hold known p1, p2, collisions, modes and movement over known
epochs, under every coverage measure. The expected figures are computed here
from those arrays with the standard library alone (medians, means, sample
standard deviations, shares of steps) and the Mann–Whitney p-values by
enumerating every split of the pooled runs (exact: no two runs' means tie).
``evite report DIR --measure all`` writes each measure's report, and every
number of table1.csv, table1.md, stats.md and measures.md is compared with
them, to the precision it is printed at.
"""

import csv
import itertools
import math
import statistics
from pathlib import Path

import numpy as np
import pytest

from evite import _core, arenas
from evite.cli import main
from evite.experiment import report
from evite.experiment.layout import RESULT_FORMAT, result_path, run_seed
from evite.params import Config, to_toml

DOCS = Path(__file__).resolve().parents[2] / "docs"

EPOCHS, RUNS, STEPS = 12, 3, 200
ARENAS = ("easy", "graph")
#: Table 1's rows per arena, in this order (the control, evite_local, runs only where phase 1 did not: graph)
METHODS = ("curiosity", "im", "evite", "evite_local", "braitenberg", "random")
#: the paper's names of the methods, and the columns of Table 1's Markdown in the paper's order
LABELS = {"curiosity": "Curiosity", "im": "IM", "evite": "EvITE", "evite_local": "EvITE, phase 1 on this arena",
          "braitenberg": "Braitenberg", "random": "random actions"}
PAPER_ORDER = ("im", "curiosity", "evite", "evite_local", "braitenberg", "random")
#: the methods that run the EvITE controller, and so have modes and decisions
CONTROLLER = ("im", "evite", "evite_local")
#: what each coverage measure reads of a run file, as docs/model.md says: its p1 array and its p2 array
MEASURE_ARRAYS = {"footprint": ("p1", "p2"), "centre": ("p1_centre", "p2_centre"), "run": ("p1_run", "p2_run"),
                  "run_epochs": ("p1_run", "p2_run_epochs"), "run_centre": ("p1_run_centre", "p2_run_centre")}
#: the runs' mean footprint p1 in graph: IM against EvITE is the one-exchange case (U = 8 of 9, exact p = 0.2),
#: Braitenberg against IM the fully separated one (U = 9, exact p = 2 / C(6, 3) = 0.1)
GRAPH_MEANS = {"curiosity": (300, 700, 500), "im": (1010, 1020, 1040), "evite": (1030, 1050, 1060),
               "evite_local": (900, 1100, 1200), "braitenberg": (4000, 4100, 4050), "random": (400, 420, 410)}
N_S = {"easy": 7, "graph": 9}
N_A = {"easy": 3, "graph": 4}


def _methods(arena):
    return [m for m in METHODS if not (m == "evite_local" and arena == "easy")]


def _with_mean(rng, mean):
    """EPOCHS integer counts whose mean is exactly ``mean``, skewed so that their median is not."""
    dev = rng.integers(-30, 60, EPOCHS)
    dev -= dev.sum() // EPOCHS
    dev[np.argmax(dev)] -= dev.sum()  # what the floor left, less than EPOCHS
    return (mean + dev).astype(np.int32)


def _run_arrays(rng, arena, method, run):
    """One run's arrays, as a run file holds them."""
    mean = GRAPH_MEANS[method][run] if arena == "graph" else int(rng.integers(200, 4000))
    p1 = _with_mean(rng, mean)
    a = {"p1": p1, "p2": (p1 - rng.integers(p1 // 4, p1 // 2)).astype(np.int32)}
    a["p1_centre"] = (p1 // 3 + rng.integers(0, 9, EPOCHS)).astype(np.int32)
    a["p2_centre"] = (a["p1_centre"] // 2 - rng.integers(0, 9, EPOCHS)).astype(np.int32)
    a["p1_run"] = np.maximum.accumulate(p1 + np.cumsum(rng.integers(50, 400, EPOCHS))).astype(np.int32)
    a["p1_run_centre"] = np.maximum.accumulate(a["p1_centre"] + np.cumsum(rng.integers(10, 300, EPOCHS))).astype(np.int32)
    for p2, p1 in (("p2_run", "p1_run"), ("p2_run_epochs", "p1_run"), ("p2_run_centre", "p1_run_centre")):
        a[p2] = np.minimum(np.cumsum(rng.integers(0, 300, EPOCHS)), a[p1]).astype(np.int32)
    a["collisions"] = rng.integers(0, STEPS, EPOCHS)
    modes = np.zeros((EPOCHS, 3), dtype=np.int64)
    if method in CONTROLLER:
        modes[:, 0] = rng.integers(0, STEPS // 2, EPOCHS)
        modes[:, 2] = rng.integers(0, 20, EPOCHS)
        modes[:, 1] = STEPS - modes[:, 0] - modes[:, 2]
    a["modes"] = modes
    a["path_m"] = rng.uniform(0.5, 3.0, EPOCHS)
    a["net_m"] = rng.uniform(0.0, 0.05, EPOCHS)
    a["free_steps"] = rng.integers(0, STEPS, EPOCHS)
    if method in CONTROLLER:
        n_s, n_a = N_S[arena], N_A[arena]
        d = rng.integers(0, 20, (n_s, n_a))
        d[rng.integers(n_s), rng.integers(n_a)] += 400  # one state and one action stand out
        a["decisions"] = d
        a["sensor_centres"] = rng.uniform(0, 4095, (n_s, 8)).astype(np.float32)
        a["motor_centres"] = rng.uniform(-1000, 1000, (n_a, 2)).astype(np.float32)
        a["sensor_space"] = np.array("distance")
        a["ir_table"] = np.array("webots2022")
    return a


CONFIG = Config().with_values({"experiment.arenas": ARENAS, "experiment.runs": RUNS, "experiment.epochs": EPOCHS,
                               "sim.steps": STEPS, "experiment.snapshot_epoch": 4})


@pytest.fixture(scope="module")
def runs():
    """{(arena, method): [each run's arrays]}, drawn once."""
    rng = np.random.default_rng(21)
    return {(a, m): [_run_arrays(rng, a, m, r) for r in range(RUNS)] for a in ARENAS for m in _methods(a)}


@pytest.fixture(scope="module")
def reports(runs, tmp_path_factory):
    """{measure: the folder of its report}, written by ``evite report --measure all`` from the hand-made run files."""
    out = tmp_path_factory.mktemp("oracle") / "repro"
    (out / "runs").mkdir(parents=True)
    (out / "config.toml").write_text(to_toml(CONFIG, title="reproduction"))
    for (arena, method), arrays in runs.items():
        grid = arenas.load(arena).grid
        for run, a in enumerate(arrays):
            visits = np.zeros((grid, grid), dtype=np.uint32)
            visits[run, : 10 + run] = 3
            path = result_path(out, arena, method, run)
            path.parent.mkdir(parents=True, exist_ok=True)
            np.savez(path, format=np.array(RESULT_FORMAT), arena=np.array(arena), method=np.array(method),
                     run=np.array(run), seed=np.array(run_seed(CONFIG, arena, method, run), dtype=np.uint64),
                     visits_early=visits // 3, visits_all=visits, n_s=np.array(N_S[arena]), n_a=np.array(N_A[arena]),
                     **a)
    # the figures are left out: they print no number, and they take seconds (test_experiment_report draws them)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(report, "fig2", lambda results, path: None)
        mp.setattr(report, "fig3", lambda results, path, **kw: None)
        assert main(["report", str(out), "--measure", "all"]) == 0
    return {m: out if m == CONFIG.experiment.measure else out / f"measure-{m}" for m in MEASURE_ARRAYS}


def test_the_papers_table1_is_the_one_docs_record():
    paper = {(r["arena"], r["method"]): tuple(float(r[k]) for k in ("p1_median", "p2_median", "p1_mean", "p2_mean"))
             for r in csv.DictReader((DOCS / "results" / "paper-table1.csv").open())}
    assert report.PAPER_TABLE1 == paper


# ---------------------------------------------------------------- the recomputation


def _values(runs, arena, method, key):
    return [int(v) for a in runs[(arena, method)] for v in a[key]]


def expected_table1(runs, measure):
    """Table 1's rows under a measure: {(arena, method): {column: value}}."""
    k1, k2 = MEASURE_ARRAYS[measure]
    rows = {}
    for arena in ARENAS:
        for method in _methods(arena):
            row = {"arena": arena, "method": method, "measure": measure, "runs": RUNS, "epochs": EPOCHS,
                   "n_s": N_S[arena], "n_a": N_A[arena]}
            for p, key in (("p1", k1), ("p2", k2)):
                v = _values(runs, arena, method, key)
                row[f"{p}_median"], row[f"{p}_mean"], row[f"{p}_std"] = statistics.median(v), statistics.mean(v), statistics.stdev(v)
            row["collisions_mean"] = statistics.mean(_values(runs, arena, method, "collisions"))
            steps = [sum(int(a["modes"][:, k].sum()) for a in runs[(arena, method)]) for k in range(3)]
            total = sum(steps)
            for k, name in enumerate(("babbling_frac", "curious_frac", "exploratory_frac")):
                row[name] = steps[k] / total if total else 0.0
            rows[(arena, method)] = row
    return rows


def _exact_two_sided_p(xa, xb):
    """The exact two-sided Mann–Whitney p of untied samples: the share of all splits of the pooled values into
    groups of their sizes whose U lies at least as far from its mean as the observed one."""
    pooled = xa + xb
    assert len(set(pooled)) == len(pooled), "the oracle's samples must not tie"
    centre = len(xa) * len(xb) / 2

    def u(group):
        rest = [pooled[k] for k in range(len(pooled)) if k not in group]
        return sum(pooled[k] > y for k in group for y in rest)

    observed = abs(u(range(len(xa))) - centre)
    splits = list(itertools.combinations(range(len(pooled)), len(xa)))
    return sum(abs(u(s) - centre) >= observed for s in splits) / len(splits)


def expected_stats(runs, measure):
    """stats.md's rows under a measure: {(arena, p1|p2, label A, label B): (median A, median B, U, p, r, Pr)}, A the
    method listed later of every pair."""
    rows = {}
    for arena in ARENAS:
        present = _methods(arena)
        for p, key in zip(("p1", "p2"), MEASURE_ARRAYS[measure]):
            means = {m: [statistics.mean(int(v) for v in a[key]) for a in runs[(arena, m)]] for m in present}
            for i, b in enumerate(present):
                for a in present[i + 1:]:
                    xa, xb = means[a], means[b]
                    u = sum(x > y for x in xa for y in xb)
                    nn = len(xa) * len(xb)
                    rows[(arena, p, LABELS[a], LABELS[b])] = (statistics.median(xa), statistics.median(xb), u,
                                                             _exact_two_sided_p(xa, xb), 2 * u / nn - 1, u / nn)
    return rows


# ---------------------------------------------------------------- reading what the report wrote


def md_tables(text):
    """Every Markdown table of a text, as lists of rows of stripped cells (the separator row left out)."""
    tables, current = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip()[1:-1].split("|")]
            if not all(set(c) <= set("-: ") for c in cells):
                current.append(cells)
        elif current:
            tables.append(current)
            current = []
    return tables


def close(cell, value, decimals):
    """A printed cell holds ``value`` to its printed precision (half a unit of its last decimal)."""
    return abs(float(cell) - value) <= 0.5 * 10 ** -decimals + 1e-9


def percent(cell, share, decimals):
    return cell.endswith("%") and close(cell.rstrip(" %"), 100 * share, decimals)


@pytest.mark.parametrize("measure", MEASURE_ARRAYS)
def test_table1_csv_equals_the_recomputation(runs, reports, measure):
    want = expected_table1(runs, measure)
    got = list(csv.DictReader((reports[measure] / "table1.csv").open()))
    assert [(r["arena"], r["method"]) for r in got] == list(want)
    for r in got:
        w = want[(r["arena"], r["method"])]
        assert set(r) == set(w)
        for k, v in w.items():
            if isinstance(v, str):
                assert r[k] == v, (k, r)
            elif k in ("runs", "epochs", "n_s", "n_a"):
                assert int(r[k]) == v, (k, r)
            else:
                assert close(r[k], v, 4), (k, r[k], v, r["arena"], r["method"])


@pytest.mark.parametrize("measure", MEASURE_ARRAYS)
def test_table1_md_equals_the_recomputation(runs, reports, measure):
    want = expected_table1(runs, measure)
    text = (reports[measure] / "table1.md").read_text()
    table, safety = md_tables(text)
    methods = [m for m in PAPER_ORDER if any(m in _methods(a) for a in ARENAS)]
    assert table[0] == ["arena", ""] + [f"{LABELS[m]} {n}" for m in methods for n in ("1 visit", "2 visits")]
    rows = table[1:]
    assert [r[:2] for r in rows] == [[a if s == "median" else "", s] for a in ARENAS for s in ("median", "average", "(std)")]
    for k, arena in enumerate(ARENAS):
        for row, stat, decimals in zip(rows[3 * k: 3 * k + 3], ("median", "mean", "std"), (0, 1, 1)):
            for c, m in enumerate(methods):
                cells = row[2 + 2 * c: 4 + 2 * c]
                if m not in _methods(arena):
                    assert cells == ["", ""]
                    continue
                for cell, p in zip(cells, ("p1", "p2")):
                    if stat == "std":
                        assert cell.startswith("(") and cell.endswith(")")
                        cell = cell[1:-1]
                    assert close(cell, want[(arena, m)][f"{p}_{stat}"], decimals), (arena, m, p, stat, cell)
    assert f"{EPOCHS} epochs x {RUNS} runs" in text
    assert "easy: n_s = 7, n_a = 3; graph: n_s = 9, n_a = 4" in text
    # collisions per epoch and the share of steps in each mode; the methods without modes show none
    assert safety[0] == ["arena", "method", "collisions per epoch", "babbling", "curious", "exploratory"]
    assert [tuple(r[:2]) for r in safety[1:]] == [(a, LABELS[m]) for a, m in want]
    for r in safety[1:]:
        w = want[next(k for k in want if k[0] == r[0] and LABELS[k[1]] == r[1])]
        assert close(r[2], w["collisions_mean"], 1)
        if w["method"] in CONTROLLER:
            for cell, k in zip(r[3:], ("babbling_frac", "curious_frac", "exploratory_frac")):
                assert percent(cell, w[k], 1), (r, k)
        else:
            assert r[3:] == ["—", "—", "—"]


@pytest.mark.parametrize("measure", MEASURE_ARRAYS)
def test_stats_md_equals_the_exact_mann_whitney_test(runs, reports, measure):
    want = expected_stats(runs, measure)
    table = md_tables((reports[measure] / "stats.md").read_text())[0]
    assert table[0] == ["arena", "measure", "A", "B", "median A", "median B", "U", "p", "r", "Pr(A > B)"]
    got = {tuple(r[:4]): r[4:] for r in table[1:]}
    assert len(got) == len(table) - 1 and set(got) == set(want)
    for key, (med_a, med_b, u, p, r, pr) in want.items():
        cells = got[key]
        assert close(cells[0], med_a, 1) and close(cells[1], med_b, 1), (key, cells)
        assert close(cells[2], u, 1), (key, cells)
        assert math.isclose(float(cells[3]), p, rel_tol=5e-3), (key, cells, p)  # printed to 3 significant digits
        assert close(cells[4], r, 2) and close(cells[5], pr, 2), (key, cells)


def test_the_known_cases_have_their_exact_p(reports):
    """The two cases whose exact p is known by hand, read from stats.md as printed."""
    table = md_tables((reports["footprint"] / "stats.md").read_text())[0]
    row = {tuple(r[:4]): r[4:] for r in table[1:]}
    # IM's runs 1010, 1020, 1040 and EvITE's 1030, 1050, 1060: ranks 1, 2, 4 against 3, 5, 6, one exchange,
    # U = 8 of 9 pairs; the splits as far from U = 4.5 are U = 8, 9, 1, 0: 4 of 20
    assert row[("graph", "p1", "EvITE", "IM")] == ["1050.0", "1020.0", "8.0", "0.2", "+0.78", "0.89"]
    # Braitenberg above IM in every run: 2 of the 20 splits are as extreme
    assert row[("graph", "p1", "Braitenberg", "IM")] == ["4050.0", "1020.0", "9.0", "0.1", "+1.00", "1.00"]


def expected_mechanism(runs, arena, method):
    """The mechanism table's figures of an (arena, method): medians over its runs."""
    figs = []
    for a in runs[(arena, method)]:
        f = {"net": 100 * statistics.mean(a["net_m"]), "path": 1000 * sum(a["path_m"]) / (EPOCHS * STEPS),
             "free": sum(int(v) for v in a["free_steps"]) / (EPOCHS * STEPS), "after1": int(a["p1_run"][0]),
             "after10": int(a["p1_run"][9])}
        if method in CONTROLLER:
            d = a["decisions"].tolist()
            per_state = [sum(row) for row in d]
            i = per_state.index(max(per_state))
            j = d[i].index(max(d[i]))
            left, right = (float(x) for x in a["motor_centres"][j])
            # the top state's centre, in the distance space: 4095 (1 - d / range) at its nearest ray
            f.update(state=per_state[i] / sum(per_state), action=d[i][j] / per_state[i], left=left, right=right,
                     wall=100 * _core.IR_RANGE * (1 - float(max(a["sensor_centres"][i])) / 4095),
                     radius=100 * _core.AXLE_LENGTH / 2 * abs(left + right) / abs(right - left))
        figs.append(f)
    return {k: statistics.median(f[k] for f in figs) for k in figs[0]}


def test_the_mechanism_table_equals_the_recomputation(runs, reports):
    text = (reports["footprint"] / "stats.md").read_text()
    mechanism, early = md_tables(text.split("## What the robot does")[1])
    assert mechanism[0][:2] == ["arena", "method"] and len(mechanism[0]) == 11
    keys = [(a, m) for a in ARENAS for m in _methods(a)]
    assert [tuple(r[:2]) for r in mechanism[1:]] == [(a, LABELS[m]) for a, m in keys]
    assert early[0] == ["arena", "method", "after 1 epoch", "after 10 epochs"]
    for (arena, method), row, erow in zip(keys, mechanism[1:], early[1:]):
        w = expected_mechanism(runs, arena, method)
        state, wall, action, left, right, radius, net, path, free = row[2:]
        if method in CONTROLLER:
            assert percent(state, w["state"], 0) and percent(action, w["action"], 0), row
            assert close(wall, w["wall"], 1) and close(radius, w["radius"], 1), row
            assert close(left, w["left"], 0) and close(right, w["right"], 0), row
        else:
            assert [state, wall, action, left, right, radius] == ["—"] * 6
        assert close(net, w["net"], 1) and close(path, w["path"], 2) and percent(free, w["free"], 0), row
        assert close(erow[2], w["after1"], 0) and close(erow[3], w["after10"], 0), erow


def test_measures_md_gives_every_measures_medians_beside_the_papers(runs, reports):
    paper = {(r["arena"], r["method"]): r for r in csv.DictReader((DOCS / "results" / "paper-table1.csv").open())}
    want = {m: expected_table1(runs, m) for m in MEASURE_ARRAYS}
    for measure in MEASURE_ARRAYS:  # every report writes the same measures.md
        (table,) = md_tables((reports[measure] / "measures.md").read_text())
        assert table[0][:4] == ["arena", "method", "paper p1", "paper p2"] and len(table[0]) == 4 + 2 * len(MEASURE_ARRAYS)
        keys = [(a, m) for a in ARENAS for m in _methods(a)]
        assert [tuple(r[:2]) for r in table[1:]] == [(a, LABELS[m]) for a, m in keys]
        for (arena, method), row in zip(keys, table[1:]):
            p = paper.get((arena, method))
            assert row[2:4] == ([p["p1_median"], p["p2_median"]] if p else ["—", "—"])
            for k, m in enumerate(MEASURE_ARRAYS):
                w = want[m][(arena, method)]
                assert close(row[4 + 2 * k], w["p1_median"], 0) and close(row[5 + 2 * k], w["p2_median"], 0), (m, row)


def test_a_sweeps_rows_are_table1s_rows_with_the_swept_value(runs, reports):
    from evite.experiment.layout import result_paths
    from evite.experiment.results import load_result

    results = [load_result(p, "footprint") for p in result_paths(CONFIG, reports[CONFIG.experiment.measure])]
    want = expected_table1(runs, "footprint")
    rows = report.sweep_rows("phase2.alpha", 0.25, results) + report.sweep_rows("phase2.alpha", 1.0, results)
    got = list(csv.DictReader(report.sweep_csv("phase2.alpha", rows).splitlines()))
    assert [(r["phase2.alpha"], r["arena"], r["method"]) for r in got] == [(v, *k) for v in ("0.25", "1.0") for k in want]
    for r in got:
        w = want[(r["arena"], r["method"])]
        assert all(close(r[k], w[k], 9) for k in ("p1_median", "p1_mean", "p1_std", "p2_mean", "collisions_mean"))
        assert int(r["runs"]) == RUNS and r["measure"] == "footprint"
    (table,) = md_tables(report.sweep_markdown("phase2.alpha", rows))
    assert table[0] == ["phase2.alpha", "arena", "method", "p1 median", "p1 mean", "p2 mean", "collisions/epoch"]
    assert [tuple(r[:3]) for r in table[1:]] == [(v, a, LABELS[m]) for v in ("0.25", "1.0") for a, m in want]
    for r in table[1:]:
        w = want[next(k for k in want if k[0] == r[1] and LABELS[k[1]] == r[2])]
        assert close(r[3], w["p1_median"], 0) and close(r[4], w["p1_mean"], 1) and close(r[5], w["p2_mean"], 1)
        assert close(r[6], w["collisions_mean"], 1)


def test_table1_md_has_a_column_pair_for_each_method_it_holds_only(runs, reports):
    from evite.experiment.layout import result_paths
    from evite.experiment.results import load_result

    results = [load_result(p, "footprint") for p in result_paths(CONFIG, reports[CONFIG.experiment.measure])]
    for kept in (("im", "evite"), ("curiosity", "evite_local", "random")):
        text = report.table1_markdown(report.table1_rows([r for r in results if r.method in kept]))
        assert md_tables(text)[0][0] == ["arena", ""] + [f"{LABELS[m]} {n}" for m in PAPER_ORDER if m in kept
                                                         for n in ("1 visit", "2 visits")]


def _result(p1, p2, modes, *, run=0, n_s=2, n_a=2):
    return report.RunResult(arena="easy", method="im", run=run, p1=np.array(p1), p2=np.array(p2),
                            collisions=np.zeros(len(p1), int), visits_early=np.zeros((2, 2)), visits_all=np.zeros((2, 2)),
                            n_s=n_s, n_a=n_a, measure="centre", modes=np.array(modes))


def test_one_epoch_of_one_run_has_no_spread():
    (row,) = report.table1_rows([_result([7], [3], [[1, 2, 1]])])
    assert (row["p1_median"], row["p1_mean"], row["p1_std"], row["p2_std"]) == (7.0, 7.0, 0.0, 0.0)
    assert (row["babbling_frac"], row["curious_frac"], row["exploratory_frac"]) == (0.25, 0.5, 0.25)
    assert (row["measure"], row["epochs"], row["runs"]) == ("centre", 1, 1)
    assert "1 epochs x 1 runs" in report.table1_markdown([row])
    # one step in all, and two epochs
    (row,) = report.table1_rows([_result([7, 9], [3, 4], [[0, 1, 0], [0, 0, 0]])])
    assert (row["babbling_frac"], row["curious_frac"], row["exploratory_frac"]) == (0.0, 1.0, 0.0)
    assert row["p1_std"] == pytest.approx(2 ** 0.5) and row["p2_std"] == pytest.approx(0.5 ** 0.5)


def test_with_a_phase_1_per_run_table1_names_the_discretisation_of_run_0():
    runs = [_result([7], [3], [[1, 2, 1]], run=r, n_s=10 + r, n_a=3 + r) for r in (2, 0, 1)]
    (row,) = report.table1_rows(runs)
    assert (row["n_s"], row["n_a"]) == (10, 3)


def test_a_report_of_one_run_under_one_measure(tmp_path, monkeypatch):
    one = [_result([7], [3], [[1, 2, 1]])]
    assert report.stats_markdown(one).splitlines()[0] == "# Significance between methods (centre per epoch)"
    (table,) = md_tables(report.measures_markdown({"centre": one}))
    assert table[1] == ["easy", "IM", "3760", "1898", "7", "3"]
    monkeypatch.setattr(report, "fig2", lambda results, path: None)
    monkeypatch.setattr(report, "fig3", lambda results, path, **kw: None)
    report.write_all(one, tmp_path, early_epoch=1)
    assert (tmp_path / "table1.md").read_text().startswith("# Table 1 (centre per epoch)\n")


def test_a_method_not_installed_here_is_named_as_it_is_and_the_reports_options_are_named():
    # a report of an old folder may name a plug-in method this machine lacks
    assert report.method_label("nowhere_module:gone") == "nowhere_module:gone"
    assert report.method_label("evite") != "evite"  # a method of its own has its label
    with pytest.raises(TypeError):
        report.report_files([], 0)
