"""The paper's outputs from per-run results: Table 1 (Markdown, CSV), Fig. 2, Fig. 3, stats.md."""

from __future__ import annotations

import csv
import io
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evite import arenas
from evite.experiment import mechanism
from evite.experiment.layout import phase1_on_target
from evite.params import MEASURE_NAMES, METHODS
from evite.experiment.stats import P_METHOD, mann_whitney
from evite.methods import resolve
from evite.outputs import save_png, write_files

#: the order Table 1's Markdown gives the experiment's methods, the paper's; any other method follows them
PAPER_ORDER = ("im", "curiosity", "evite", "evite_local", "braitenberg", "random")


def method_label(method: str) -> str:
    """A method's name in tables and figures: its label (evite.methods.Traits), or its name when it has none or is
    not installed here (a report of an old folder)."""
    try:
        return resolve(method).label
    except ValueError:
        return method


def ordered(methods, first=METHODS) -> list[str]:
    """Methods in the order reports give them: those of ``first`` in its order (the experiment's), then the others
    in the order given."""
    methods = list(dict.fromkeys(methods))
    return [m for m in first if m in methods] + [m for m in methods if m not in first]


def _colour(method: str, methods) -> str:
    """A method's colour in the figures: the same for an experiment's method whichever others ran beside it."""
    return f"C{(list(METHODS) + [m for m in ordered(methods) if m not in METHODS]).index(method)}"

#: what p1 and p2 count under each coverage measure (experiment.measure; docs/model.md, "Coverage"): a short name
#: for titles, then what p1 and what p2 count
_RUN = ", read at each epoch's end"
MEASURE_P1 = {"footprint": "squares the robot's disk covered in the epoch",
              "centre": "squares the robot's centre entered in the epoch",
              "run": "squares the robot's disk covered since the run began" + _RUN,
              "run_epochs": "squares the robot's disk covered since the run began" + _RUN,
              "run_centre": "squares the robot's centre entered since the run began" + _RUN}
MEASURE_P2 = {"footprint": "those covered twice in the epoch", "centre": "those entered twice in the epoch",
              "run": "those covered twice since the run began", "run_epochs": "those covered in two epochs or more",
              "run_centre": "those entered twice since the run began"}
#: a result file's measures, in the order reports list them
MEASURE_ORDER = tuple(MEASURE_NAMES)


def measure_text(measure: str) -> str:
    """What p1 and p2 count under a measure, as one sentence's clause."""
    return f"p1 counts the {MEASURE_P1[measure]}, p2 {MEASURE_P2[measure]}"


@dataclass
class RunResult:
    """One (arena, method, run): per-epoch figures and the visit maps."""

    arena: str
    method: str
    run: int
    p1: np.ndarray  #: (E,) squares visited at least once per epoch
    p2: np.ndarray  #: (E,) at least twice
    collisions: np.ndarray  #: (E,) steps in contact per epoch
    visits_early: np.ndarray  #: (grid, grid) cumulative visits after the early snapshot epoch
    visits_all: np.ndarray  #: (grid, grid) cumulative visits after all epochs
    n_s: int
    n_a: int
    measure: str  #: what p1 and p2 count (experiment.measure)
    modes: np.ndarray | None = None  #: (E, 3) steps babbling, curious, exploratory per epoch (zeros for Curiosity)
    p1_run: np.ndarray | None = None  #: (E,) squares covered since the run began, at each epoch's end
    motion: object = None  #: an evite.experiment.mechanism.Motion: how the robot moved and what it chose (or None)


TABLE1_COLUMNS = [
    "arena", "method", "measure", "runs", "epochs",
    "p1_median", "p1_mean", "p1_std", "p2_median", "p2_mean", "p2_std",
    "collisions_mean", "babbling_frac", "curious_frac", "exploratory_frac", "n_s", "n_a",
]


def _group(results: list[RunResult]) -> dict[tuple[str, str], list[RunResult]]:
    g: dict[tuple[str, str], list[RunResult]] = {}
    for r in results:
        g.setdefault((r.arena, r.method), []).append(r)
    for v in g.values():
        v.sort(key=lambda r: r.run)
    return g


def _arenas_in_order(results: list[RunResult]) -> list[str]:
    seen: list[str] = []
    for r in results:
        if r.arena not in seen:
            seen.append(r.arena)
    return seen


def table1_rows(results: list[RunResult]) -> list[dict]:
    """Median, mean and std of p1 and p2 over every epoch of every run, per arena and method (the paper's Table 1)."""
    rows = []
    g = _group(results)
    for arena in _arenas_in_order(results):
        for method in ordered(r.method for r in results):
            runs = g.get((arena, method))
            if not runs:
                continue
            p1 = np.concatenate([r.p1 for r in runs]).astype(float)
            p2 = np.concatenate([r.p2 for r in runs]).astype(float)
            col = np.concatenate([r.collisions for r in runs]).astype(float)
            modes = np.sum([r.modes.sum(axis=0) for r in runs if r.modes is not None], axis=0) if runs[0].modes is not None else np.zeros(3)
            frac = modes / modes.sum() if np.sum(modes) > 0 else np.zeros(3)
            rows.append({
                "arena": arena, "method": method, "measure": runs[0].measure, "runs": len(runs),
                "epochs": int(runs[0].p1.size),
                "p1_median": float(np.median(p1)), "p1_mean": float(p1.mean()), "p1_std": float(p1.std(ddof=1)) if p1.size > 1 else 0.0,
                "p2_median": float(np.median(p2)), "p2_mean": float(p2.mean()), "p2_std": float(p2.std(ddof=1)) if p2.size > 1 else 0.0,
                "collisions_mean": float(col.mean()),
                "babbling_frac": float(frac[0]), "curious_frac": float(frac[1]), "exploratory_frac": float(frac[2]),
                "n_s": runs[0].n_s, "n_a": runs[0].n_a,
            })
    return rows


def table1_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=TABLE1_COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()})
    return buf.getvalue()


def table1_markdown(rows: list[dict]) -> str:
    """The paper's layout: per arena, median / average / (std) rows; per method, 1-visit and 2-visit columns."""
    methods = ordered((r["method"] for r in rows), first=PAPER_ORDER)
    head = "| arena | | " + " | ".join(f"{method_label(m)} 1 visit | {method_label(m)} 2 visits" for m in methods) + " |"
    sep = "| --- | --- | " + " | ".join("---: | ---:" for _ in methods) + " |"
    out = [head, sep]
    by = {(r["arena"], r["method"]): r for r in rows}
    for arena in dict.fromkeys(r["arena"] for r in rows):
        for label, key, fmt in (("median", "median", "{:.0f}"), ("average", "mean", "{:.1f}"), ("(std)", "std", "({:.1f})")):
            cells = []
            for m in methods:
                r = by.get((arena, m))
                cells += [fmt.format(r[f"p1_{key}"]), fmt.format(r[f"p2_{key}"])] if r else ["", ""]
            out.append(f"| {arena if label == 'median' else ''} | {label} | " + " | ".join(cells) + " |")
    # the discretisation of phase 1's arena, which every method but those with a phase 1 of their own reads
    shared = {}
    for r in rows:
        if not phase1_on_target(r["method"]):
            shared.setdefault(r["arena"], r)
    ns = "; ".join(f"{a}: n_s = {r['n_s']}, n_a = {r['n_a']}" for a, r in shared.items())
    runs = rows[0]["runs"] if rows else 0
    epochs = rows[0]["epochs"] if rows else 0
    measure = rows[0]["measure"]
    note = (f"\nMeasure: {MEASURE_NAMES[measure]}: {measure_text(measure)}. Median, average and std over every epoch "
            f"of every run, {epochs} epochs x {runs} runs.")
    if ns:
        note += f" Discretisation: {ns}."
    return "\n".join(out) + "\n" + note + "\n"


#: the paper's Table 1: (p1 median, p2 median, p1 average, p2 average) per arena and method
PAPER_TABLE1 = {
    ("easy", "im"): (3760, 1898, 3796.7, 1921.9), ("easy", "curiosity"): (2884, 2106, 2843.1, 2104.0),
    ("easy", "evite"): (4105, 2514, 3999.1, 2501.3),
    ("graph", "im"): (3693, 2123, 3974.8, 2136.4), ("graph", "curiosity"): (3232, 1960, 3510.1, 1942.1),
    ("graph", "evite"): (3995, 1774, 4222.6, 1825.1),
    ("maze", "im"): (3614, 1831, 3779.0, 1788.2), ("maze", "curiosity"): (2102, 1251, 2362.5, 1279.9),
    ("maze", "evite"): (4553, 2050, 5005.5, 2082.4),
}


def measures_markdown(by_measure: dict[str, list[RunResult]]) -> str:
    """p1 and p2 medians of every (arena, method) under each coverage measure, beside the paper's Table 1."""
    measures = [m for m in MEASURE_ORDER if m in by_measure]
    rows = {m: {(r["arena"], r["method"]): r for r in table1_rows(by_measure[m])} for m in measures}
    keys = list(rows[measures[0]])
    head = ("| arena | method | paper p1 | paper p2 | "
            + " | ".join(f"{MEASURE_NAMES[m]} p1 | p2" for m in measures) + " |")
    lines = ["# p1 and p2 under every coverage measure", "",
             "Medians over every epoch of every run. " + " ".join(
                 f"**{MEASURE_NAMES[m]}** (`{m}`): {measure_text(m)}." for m in measures), "",
             head, "| --- | --- | ---: | ---: | " + " | ".join("---: | ---:" for _ in measures) + " |"]
    for arena, method in keys:
        paper = PAPER_TABLE1.get((arena, method))
        cells = [f"{paper[0]}", f"{paper[1]}"] if paper else ["—", "—"]
        for m in measures:
            r = rows[m].get((arena, method))
            cells += [f"{r['p1_median']:.0f}", f"{r['p2_median']:.0f}"] if r else ["", ""]
        lines.append(f"| {arena} | {method_label(method)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def safety_markdown(rows: list[dict]) -> str:
    """Collisions per epoch (the paper's "safe exploration" perspective) and the share of steps in each mode."""
    out = ["| arena | method | collisions per epoch | babbling | curious | exploratory |",
           "| --- | --- | ---: | ---: | ---: | ---: |"]
    for r in rows:
        fracs = [r[k] for k in ("babbling_frac", "curious_frac", "exploratory_frac")]
        # a controller without modes (a network, the references) spent no step in any
        modes = ("—", "—", "—") if not any(fracs) else tuple(f"{100 * f:.1f} %" for f in fracs)
        out.append(f"| {r['arena']} | {method_label(r['method'])} | {r['collisions_mean']:.1f} | " + " | ".join(modes) + " |")
    return "\n".join(out) + "\n\nA collision is a step that ends in contact with a wall; modes are those of the EvITE controller.\n"


def stats_markdown(results: list[RunResult], *, steps: int | None = None) -> str:
    """Mann–Whitney U between each pair of methods per arena, on each run's mean p1 (and p2); then, given the
    steps per epoch, the mechanism table (:mod:`evite.experiment.mechanism`)."""
    g = _group(results)
    measure = results[0].measure
    lines = [f"# Significance between methods ({MEASURE_NAMES[measure]})", "",
             f"Measure: {measure_text(measure)}.",
             "Two-sided Mann–Whitney U over runs; each run is summarised by its mean p1 (or p2) over epochs.",
             P_METHOD,
             "Effect sizes: the rank-biserial correlation r = 2U/(n_a n_b) - 1 and Pr(A > B).", "",
             "| arena | measure | A | B | median A | median B | U | p | r | Pr(A > B) |",
             "| --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for arena in _arenas_in_order(results):
        present = [m for m in ordered(r.method for r in results) if (arena, m) in g]
        for measure in ("p1", "p2"):
            for a, b in itertools.combinations(reversed(present), 2):
                xa = [getattr(r, measure).mean() for r in g[(arena, a)]]
                xb = [getattr(r, measure).mean() for r in g[(arena, b)]]
                c = mann_whitney(xa, xb, name_a=a, name_b=b)
                lines.append(f"| {arena} | {measure} | {method_label(a)} | {method_label(b)} | {c.median_a:.1f} | {c.median_b:.1f} | "
                             f"{c.u:.1f} | {c.p_value:.3g} | {c.rank_biserial:+.2f} | {c.prob_superiority:.2f} |")
    text = "\n".join(lines) + "\n"
    rows = mechanism.rows(results, steps) if steps else []
    table = mechanism.markdown(rows, {r["method"]: method_label(r["method"]) for r in rows})
    return text + ("\n" + table if table else "")


def fig2(results: list[RunResult], path: Path) -> None:
    """Writes :func:`fig2_figure` as a PNG."""
    save_png(fig2_figure(results), path)


def fig2_figure(results: list[RunResult]):
    """p1 against epoch: median and quartiles over runs, one panel per arena, the legend below the panels."""
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

    g = _group(results)
    arenas = _arenas_in_order(results)
    runs_n = max(len(v) for v in g.values())
    fig = Figure(figsize=(4.5 * len(arenas), 4.2), dpi=100)
    axes = fig.subplots(1, len(arenas), squeeze=False)
    handles = {}
    measure = results[0].measure
    methods = ordered(r.method for r in results)
    for ax, arena in zip(axes[0], arenas):
        for m in methods:
            runs = g.get((arena, m))
            if not runs:
                continue
            p1 = np.stack([r.p1 for r in runs]).astype(float)
            epochs = np.arange(1, p1.shape[1] + 1)
            q1, med, q3 = np.percentile(p1, [25, 50, 75], axis=0)
            colour = _colour(m, methods)
            (line,) = ax.plot(epochs, med, color=colour, label=method_label(m))
            ax.fill_between(epochs, q1, q3, color=colour, alpha=0.25, lw=0)
            handles[m] = line
        ax.set_title(arena)
        ax.set_xlabel("epoch")
        ax.set_ylabel(f"p1 ({MEASURE_NAMES[measure]})")
    fig.legend([handles[m] for m in methods if m in handles], [method_label(m) for m in methods if m in handles],
               loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.suptitle(f"p1 ({MEASURE_NAMES[measure]}): {MEASURE_P1[measure]}\n"
                 f"line: median over {runs_n} runs; band: quartiles (25th to 75th percentile)", fontsize=9)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def _arena_of(name: str, given: dict | None):
    """The arena a result names, to draw its walls: from ``given``, else a name :mod:`evite.arenas` knows."""
    if given and name in given:
        return given[name]
    try:
        return arenas.load(name)
    except (ValueError, FileNotFoundError):
        return None


def fig3(results: list[RunResult], path: Path, *, early_epoch: int, arenas: dict | None = None) -> None:
    """Writes :func:`fig3_figure` as a PNG."""
    save_png(fig3_figure(results, early_epoch=early_epoch, arenas=arenas), path)


def fig3_figure(results: list[RunResult], *, early_epoch: int, arenas: dict | None = None):
    """Cumulative visit maps (summed over runs) after `early_epoch` and after all epochs, per method and arena.

    Colour is the number of visits per coverage square on a log scale (one
    colour bar for every panel); never-visited squares are left blank. Walls
    are drawn over the map, axes in metres. ``arenas`` maps a result's arena
    name to its Arena (default: looked up by name).
    """
    from matplotlib.collections import LineCollection  # imported here: matplotlib takes most of a second
    from matplotlib.colors import LogNorm  # imported here: matplotlib takes most of a second
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second
    from matplotlib.ticker import MaxNLocator  # imported here: matplotlib takes most of a second

    g = _group(results)
    names = _arenas_in_order(results)
    methods = [m for m in ordered(r.method for r in results) if any((a, m) in g for a in names)]
    cols = [(a, "early") for a in names] + [(a, "all") for a in names]
    epochs = max(r.p1.size for r in results)
    runs_n = max(len(v) for v in g.values())
    maps = {(a, m, when): np.sum([r.visits_early if when == "early" else r.visits_all for r in g[(a, m)]], axis=0)
            for a in names for m in methods if (a, m) in g for when in ("early", "all")}
    top = max([float(v.max()) for v in maps.values()] + [1.0])
    norm = LogNorm(vmin=1.0, vmax=max(top, 10.0))
    # a fixed layout, in inches, instead of tight_layout: measuring 36 panels' text costs more than drawing them
    panel, gap_w, gap_h, left, right, bottom, top = 2.1, 0.4, 0.55, 0.45, 1.2, 0.4, 0.45
    width = left + len(cols) * panel + (len(cols) - 1) * gap_w + right
    height = bottom + len(methods) * panel + (len(methods) - 1) * gap_h + top
    fig = Figure(figsize=(width, height), dpi=100)
    axes = fig.subplots(len(methods), len(cols), squeeze=False,
                        gridspec_kw={"left": left / width, "right": 1 - right / width, "bottom": bottom / height,
                                     "top": 1 - top / height, "wspace": gap_w / panel, "hspace": gap_h / panel})
    walls = {a: (lambda arena: None if arena is None else (arena, np.asarray(arena.walls, float).reshape(-1, 2, 2)))(
        _arena_of(a, arenas)) for a in names}
    image = None
    for i, m in enumerate(methods):
        for j, (a, when) in enumerate(cols):
            ax = axes[i, j]
            arena, segments = walls[a] or (None, None)
            if arena is not None:
                x0, y0 = arena.bounds[0], arena.bounds[1]
                extent = (x0, x0 + arena.square_side, y0, y0 + arena.square_side)
            else:
                extent = None
            if (a, m, when) in maps:
                shown = np.ma.masked_less(maps[(a, m, when)], 1)
                image = ax.imshow(shown, origin="lower", cmap="magma", norm=norm, extent=extent, interpolation="nearest")
            else:
                ax.text(0.5, 0.5, "not run here", ha="center", va="center", fontsize=7, transform=ax.transAxes)
            if arena is not None:
                ax.add_collection(LineCollection(segments, colors="0.55", linewidths=1.0))
                ax.set_xlim(extent[0], extent[1])
                ax.set_ylim(extent[2], extent[3])
            ax.set_aspect("equal")
            ax.xaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 5, 10]))
            ax.yaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 5, 10]))
            ax.tick_params(labelsize=6)
            if i == len(methods) - 1:
                ax.set_xlabel("x (m)", fontsize=7)
            if j == 0:
                ax.set_ylabel("y (m)", fontsize=7)
            after = early_epoch if when == "early" else epochs
            # y given: matplotlib then leaves the title where it is instead of measuring every tick label of the
            # axes at each draw to lift it over them (the x tick labels are below, so it stays where it would)
            ax.set_title(f"{method_label(m)}, {a}:\nafter {after} epochs", fontsize=7, y=1.0)
    if image is not None:
        bar = fig.colorbar(image, cax=fig.add_axes((1 - (right - 0.25) / width, bottom / height, 0.18 / width,
                                                    1 - (bottom + top) / height)))
        bar.set_label(f"visits per square, summed over {runs_n} runs (log scale; blank: never)", fontsize=7)
        bar.ax.tick_params(labelsize=6)
    return fig


def report_files(results: list[RunResult], *, early_epoch: int, arenas: dict | None = None,
                 steps: int | None = None) -> dict[str, object]:
    """table1.md, table1.csv, stats.md, fig2.png and fig3.png by name: the texts, and the figures as
    ``matplotlib`` figures (``evite.outputs.write_files`` writes them).

    ``arenas``: a result's arena name to its Arena, for fig3's walls (default: looked up by name); ``steps``: the
    steps per epoch, for stats.md's mechanism table (none without it).
    """
    rows = table1_rows(results)
    measure = results[0].measure
    return {
        "table1.md": f"# Table 1 ({MEASURE_NAMES[measure]})\n\n" + table1_markdown(rows)
                     + "\n## Collisions and modes\n\n" + safety_markdown(rows),
        "table1.csv": table1_csv(rows),
        "stats.md": stats_markdown(results, steps=steps),
        "fig2.png": fig2_figure(results),
        "fig3.png": fig3_figure(results, early_epoch=early_epoch, arenas=arenas),
    }


def write_all(results: list[RunResult], out_dir: Path, *, early_epoch: int, arenas: dict | None = None,
              steps: int | None = None) -> dict[str, Path]:
    """Writes :func:`report_files` into out_dir; returns their paths."""
    return write_files(out_dir, report_files(results, early_epoch=early_epoch, arenas=arenas, steps=steps))


# ---------------------------------------------------------------- a sweep


def sweep_rows(name: str, value, results: list[RunResult]) -> list[dict]:
    """Table 1's rows of one value's reproduction, each with the swept field's value."""
    return [{name: value, **row} for row in table1_rows(results)]


def sweep_csv(name: str, rows: list[dict]) -> str:
    """sweep.csv: the swept field, then Table 1's columns, one row per (value, arena, method)."""
    cols = [name] + TABLE1_COLUMNS
    return ",".join(cols) + "\n" + "".join(",".join(str(r[c]) for c in cols) + "\n" for r in rows)


def sweep_markdown(name: str, rows: list[dict]) -> str:
    """sweep.md: per value, arena and method, p1's median and mean, p2's mean and the collisions per epoch."""
    md = [f"# Sweep of {name}", "", f"| {name} | arena | method | p1 median | p1 mean | p2 mean | collisions/epoch |",
          "| ---: | --- | --- | ---: | ---: | ---: | ---: |"]
    md += [f"| {r[name]} | {r['arena']} | {method_label(r['method'])} | {r['p1_median']:.0f} | {r['p1_mean']:.1f} | "
           f"{r['p2_mean']:.1f} | {r['collisions_mean']:.1f} |" for r in rows]
    return "\n".join(md) + "\n"
