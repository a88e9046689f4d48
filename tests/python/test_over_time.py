"""p1 since the run began after given epochs (evite.experiment.over_time), against hand-made runs."""

import numpy as np

from evite.experiment.over_time import epoch_rows, epochs_markdown
from evite.experiment.report import RunResult
from evite.experiment.stats import mann_whitney


def _run(method, run, p1_run):
    p = np.asarray(p1_run)
    return RunResult(arena="easy", method=method, run=run, p1=p, p2=p // 2, collisions=np.zeros_like(p),
                     visits_early=np.zeros((2, 2)), visits_all=np.zeros((2, 2)), n_s=2, n_a=2, measure="run",
                     p1_run=p)


def test_each_epoch_reads_the_runs_count_at_its_end_and_evite_is_tested_against_im():
    results = [_run("im", 0, [10, 20, 30]), _run("im", 1, [11, 25, 31]), _run("im", 2, [9, 19, 40]),
               _run("evite", 0, [50, 60, 70]), _run("evite", 1, [5, 61, 71]), _run("evite", 2, [55, 66, 30])]
    rows = epoch_rows("phase2.prior", "random", results, epochs=(1, 3, 10))
    got = {(r["method"], r["epoch"]): r for r in rows}
    assert sorted(got) == [("evite", 1), ("evite", 3), ("im", 1), ("im", 3)]  # epoch 10 is beyond the runs
    assert got[("im", 1)]["p1_median"] == 10 and got[("im", 3)]["p1_median"] == 31
    assert got[("evite", 1)]["p1_median"] == 50 and got[("evite", 3)]["p1_median"] == 70
    assert got[("evite", 3)]["p_vs_im"] == mann_whitney([70, 71, 30], [30, 31, 40]).p_value
    assert np.isnan(got[("im", 1)]["p_vs_im"]) and all(r["phase2.prior"] == "random" for r in rows)
    md = epochs_markdown("phase2.prior", rows)
    assert "| random | easy | EvITE | 50 (p = " in md and "| random | easy | IM | 10 | 31 |" in md
