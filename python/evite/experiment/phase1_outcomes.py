"""phase1.md: what each phase 1 of a reproduction gave (docs/experiment.md, "phase1.md").

One row per phase-1 run the reproduction read: Curiosity's p1 (the median over its runs' epochs, under the
reproduction's measure) beside random actions' in the same arena, whether it explores by the fidelity rule's test
(p1 at least :data:`EXPLORES_P1` and above random actions'), and the figures of
:func:`evite.evolution.outcome.outcome` over the run's discretisation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evite.evolution.outcome import EXPLORES_P1, outcome, phase1_markdown
from evite.phase2.discretise import discretisation_path, load_discretisation
from evite.experiment.layout import arena_name, phase1_runs
from evite.outputs import write_text

def _median_p1(results, arena: str, method: str, run: int | None) -> float:
    runs = [r for r in results if (r.arena, r.method) == (arena, method) and run in (None, r.run)]
    return float(np.median(np.concatenate([r.p1 for r in runs]))) if runs else float("nan")


def phase1_rows(config, p1_root: Path, results) -> list[dict]:
    """One row per phase-1 run of a reproduction (the columns :func:`phase1_markdown` shows), in :func:`phase1_runs`'s order; ``results``
    are the reproduction's run results under its measure. Curiosity is measured in the phase-1 arena only: a
    phase 1 of another arena (the control's) has no Curiosity p1."""
    rows = []
    for (arena, run), (folder, c) in phase1_runs(config, Path(p1_root)).items():
        disc = load_discretisation(discretisation_path(folder, c))
        curiosity = _median_p1(results, arena, "curiosity", run) if arena == arena_name(config.phase1.arena) \
            else float("nan")
        rnd = _median_p1(results, arena, "random", None)
        rows.append({"arena": arena, "run": "shared" if run is None else run, "curiosity_p1": curiosity,
                     "random_p1": rnd,
                     "explores": None if np.isnan(curiosity) else bool(curiosity >= EXPLORES_P1 and curiosity > rnd),
                     **outcome(c, folder, motor_centres=disc.motor_centres)})
    return rows


def write_phase1(config, out: Path, p1_root: Path, results) -> Path:
    """Writes ``out/phase1.md`` of a finished reproduction (and returns it)."""
    return write_text(Path(out) / "phase1.md", phase1_markdown(phase1_rows(config, p1_root, results),
                                                                config.experiment.measure))
