"""Plots of a phase-1 run."""

from __future__ import annotations

from pathlib import Path

from evite.outputs import save_png


def plot_fitness(log: list[dict], png: Path, *, title: str = "",
                 measure: tuple[str, str] = ("sensori-motor entropy", "nats")) -> None:
    """Writes :func:`fitness_figure` as the PNG ``png``."""
    save_png(fitness_figure(log, title=title, measure=measure), png)


def fitness_figure(log: list[dict], *, title: str = "", measure: tuple[str, str] = ("sensori-motor entropy", "nats")):
    """Best, elite and mean fitness per generation, with n_s and n_a on a second axis: a ``matplotlib`` figure.

    Args:
        log: rows as run_evolution writes them (generation, best, mean, elite, n_s, n_a, ...).
    """
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

    g = [r["generation"] for r in log]
    fig = Figure(figsize=(7, 4), dpi=120)
    ax = fig.add_subplot()
    ax.plot(g, [r["elite"] for r in log], label="elite (best kept)", color="tab:red")
    ax.plot(g, [r["best"] for r in log], label="best of generation", color="tab:orange", lw=0.8)
    ax.plot(g, [r["mean"] for r in log], label="mean of generation", color="tab:blue", lw=0.8)
    ax.set_xlabel("generation")
    ax.set_ylabel(f"fitness: {measure[0]} ({measure[1]})")
    ax2 = ax.twinx()
    ax2.plot(g, [r["n_s"] for r in log], color="0.5", ls="--", lw=0.8, label="n_s (sensor clusters)")
    ax2.plot(g, [r["n_a"] for r in log], color="0.5", ls=":", lw=0.8, label="n_a (motor clusters)")
    if max(max(r["n_s"], r["n_a"]) for r in log) > 0:  # a fitness without clusters logs none
        ax2.set_yscale("log")
    ax2.set_ylabel("ε-clusters so far")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="lower right", fontsize=7)
    if title:
        ax.set_title(title)
    # fixed margins for the two axes' labels (tight_layout would measure every text first, a third of the time)
    fig.subplots_adjust(left=0.1, right=0.89, bottom=0.12, top=0.92 if title else 0.97)
    return fig
