"""p1 over a run's epochs: the squares covered since the run began, after given epochs, per arena and method, and
EvITE's against IM's at each (a sweep's ``sweep-epochs.md``; docs/experiment.md, "evite sweep").

Whether a lead EvITE's prior gives it lasts is read here: after 1 epoch the prior is all EvITE has over IM, after
2,000 what IM learned in the run has had its time (the paper's §5: "never compensated for").
"""

from __future__ import annotations

import numpy as np

from evite.experiment.report import method_label
from evite.experiment.stats import P_METHOD, mann_whitney

#: the epochs after which the table reads the runs (those beyond a run's epochs are left out)
EPOCHS = (1, 10, 50, 500, 2000)
#: the methods whose runs are tested against IM's at each epoch: EvITE, IM's controller with a prior
AGAINST_IM = ("evite",)


def epoch_rows(name: str, value, results, epochs=EPOCHS) -> list[dict]:
    """Per arena, method and epoch e of ``epochs`` within the runs: the median over runs of p1 since the run
    began at e's end (``p1_run[e - 1]``), and for EvITE the two-sided Mann–Whitney p of its runs against IM's."""
    by: dict[tuple[str, str], list] = {}
    for r in results:
        by.setdefault((r.arena, r.method), []).append(np.asarray(r.p1_run))
    rows = []
    for (arena, method), runs in by.items():
        runs = np.stack(runs)
        for e in (e for e in epochs if e <= runs.shape[1]):
            row = {name: value, "arena": arena, "method": method, "epoch": e, "runs": len(runs),
                   "p1_median": float(np.median(runs[:, e - 1])), "p_vs_im": float("nan")}
            im = by.get((arena, "im"))
            if method in AGAINST_IM and im is not None:
                row["p_vs_im"] = mann_whitney(runs[:, e - 1], np.stack(im)[:, e - 1], name_a=method, name_b="im").p_value
            rows.append(row)
    return rows


def epochs_csv(name: str, rows: list[dict]) -> str:
    cols = [name, "arena", "method", "epoch", "runs", "p1_median", "p_vs_im"]
    return ",".join(cols) + "\n" + "".join(",".join(str(r[c]) for c in cols) + "\n" for r in rows)


def epochs_markdown(name: str, rows: list[dict]) -> str:
    """Per value and arena, one row per method: p1 since the run began after each epoch; for EvITE, p against
    IM's runs in brackets."""
    epochs = sorted({r["epoch"] for r in rows})
    md = [f"# p1 since the run began, after each epoch ({name})", "",
          "Median over runs of the squares covered since the run began, at the end of the epoch; EvITE's p: "
          "two-sided Mann–Whitney against IM's runs at that epoch.", P_METHOD, "",
          f"| {name} | arena | method | " + " | ".join(f"after {e}" for e in epochs) + " |",
          "| ---: | --- | --- | " + " | ".join("---:" for _ in epochs) + " |"]
    keys = list(dict.fromkeys((r[name], r["arena"], r["method"]) for r in rows))
    for v, arena, method in keys:
        cells = []
        for e in epochs:
            r = next((r for r in rows if (r[name], r["arena"], r["method"], r["epoch"]) == (v, arena, method, e)), None)
            if r is None:
                cells.append("")
                continue
            cells.append(f"{r['p1_median']:.0f}" + (f" (p = {r['p_vs_im']:.3g})" if not np.isnan(r["p_vs_im"]) else ""))
        md.append(f"| {v} | {arena} | {method_label(method)} | " + " | ".join(cells) + " |")
    return "\n".join(md) + "\n"
