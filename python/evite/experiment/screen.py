"""A screen of readings: one reproduction per set of changes to a base tree, summarised in one table and one figure.

A reading is a set of field changes from the base (``{}`` is the base
itself). Each reading runs as a reproduction in a folder of its own, whose
``config.toml`` reruns it; readings that share every field phase 1 reads
share one phase 1, and the reference runs (Braitenberg, random actions),
which depend on the world and the run alone, run once for every reading
that agrees on them (out/references). Everything resumes: a killed screen rerun into the same
folder finishes what is missing.

Per reading the summary gives, for the arena the screen runs in: each
method's p1 median and collisions per epoch, the discretisation's n_s and
n_a, and for the EvITE controller (IM, EvITE) the share of babbling steps
over the run and over its last tenth, and the epoch at which its windows
first fill (the first epoch with a step out of babbling); what the robot
does (the share of steps in the EvITE controller's most visited state, the
net displacement per 100 steps, the run's coverage after its first epochs:
evite.experiment.mechanism); and how far the reading departs from the
paper's text (:data:`LITERAL`). The rule that chooses among readings
(docs/fidelity.md, :func:`choose`) is evaluated on these figures.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from evite import params
from evite.evolution.outcome import EXPLORES_P1
from evite.evolution.run import phase1_key
from evite.experiment import mechanism
from evite.experiment.layout import CONFIG_REMEDY
from evite.experiment.phase1_outcomes import phase1_rows
from evite.experiment.plan import check_config
from evite.experiment.report import MEASURE_NAMES
from evite.experiment.reproduce import reproduce
from evite.experiment.results import load_result
from evite.outputs import save_png, write_text
from evite.readback import BadFile
from evite.target import EPUCK2

#: the robot's budget of (state, action) pairs at lam = 500, mu = 60: the e-puck2 build's n_s x n_a (docs/controller.md)
ROBOT_PAIRS = EPUCK2.max_sensor_clusters * EPUCK2.max_action_clusters
#: "most seeds" of rules 1 and 2 (docs/history/fidelity.md, the third round): this share of the phase-1 runs, 12 of 15 or
#: 8 of 10
MOST = 0.8

#: the open choices on which the paper's text states a value: the values that read it literally, and its words
#: (docs/fidelity.md, "The default reading, choice by choice"); a field the text is silent on is not here
LITERAL: dict[str, tuple[tuple, str]] = {
    "clusters.sensor_space": (("raw",), "§3.1: s_t the sensor value vector; §4: epsilon 450"),
    "clusters.kmeans_input": (("vectors", "unique"), "§3.2: k-means \"launched on the set of sensor vectors\""),
    "phase1.clusters": (("genome",), "[3]: the sensori-motor states an individual discovers, transmitted to its "
                        "offspring only in a cultural mode"),
    "phase2.babble_test": (("all_below",), "§3.3: |Z(i, j)| less than lambda for all actions j"),
    "phase2.babble_threshold": ((0,), "§3.3: less than lambda"),
    "phase2.motor_vector": (("redraw",), "§3.3: a_t selected uniformly in the j-th cluster at time t"),
    "experiment.phase1_runs": (("per_run",), "§4: averaged out of 15 independent runs"),
    "phase2.lam": ((500,), "§4: lambda = 500"),
    "phase2.mu": ((60,), "§4: mu = 60"),
    "experiment.measure": (("run", "run_epochs"), "§4: p_1 visited at least once per run"),
    "sim.time_step": ((0.064,), "§4: 175 time steps to cross the arena at average speed"),
}


def departures(config: params.Config) -> list[str]:
    """The fields of a tree whose values depart from the paper's text (:data:`LITERAL`), in its order; a field
    the tree does not have (yet) counts as its default."""
    names = set(params.field_names())
    return [k for k, (values, _) in LITERAL.items() if k in names and config.get(k) not in values]
#: "most visited states leave babbling": the babbling share of the last tenth of the epochs is below this
BABBLING_LEFT = 0.5
#: the methods a screen runs
SCREEN_METHODS = ("curiosity", "im", "evite", "braitenberg", "random")
CONTROLLER_METHODS = ("im", "evite")
#: the file a reading's folder holds when the reading could not run: the reason
NOT_RUN = "not-run.txt"
_COLOURS = {"curiosity": "tab:blue", "im": "tab:orange", "evite": "tab:green", "braitenberg": "tab:grey",
            "random": "tab:brown"}


def reading_name(changes: dict) -> str:
    """``base`` or ``field=value+field=value`` in the order given."""
    if not changes:
        return "base"
    return "+".join(f"{k}={_text(v)}" for k, v in changes.items())


def _text(v) -> str:
    return ",".join(v) if isinstance(v, tuple) else str(v)


def _folder(name: str) -> str:
    return name.replace("/", "_").replace(" ", "")


def parse_change(text: str) -> dict:
    """``field=value[;field=value...]`` (lists comma-separated) as {dotted name: value}."""
    out = {}
    for part in text.split(";"):
        if not part.strip():
            continue
        if "=" not in part:
            raise ValueError(f"a change must be FIELD=VALUE, got {part!r}")
        name, value = part.split("=", 1)
        name = name.strip()
        out[name] = params.parse_value(name, value)
    if not out:
        raise ValueError(f"empty change {text!r}")
    return out


def one_at_a_time(vary: list[str]) -> list[dict]:
    """The readings of ``--vary FIELD=V1,V2,...``: each value alone, changed from the base."""
    readings = []
    for spec in vary:
        if "=" not in spec:
            raise ValueError(f"--vary takes FIELD=V1,V2,..., got {spec!r}")
        name, values = spec.split("=", 1)
        name = name.strip()
        kind = params.field_kind(name)
        if kind is tuple:
            raise ValueError(f"--vary {name}: a list field; give each reading with --change")
        for v in values.split(","):
            if v.strip():
                readings.append({name: params.parse_value(name, v)})
    return readings


def _key_hash(config: params.Config) -> str:
    return hashlib.sha256(json.dumps(phase1_key(config), sort_keys=True).encode()).hexdigest()[:12]


def plan(base: params.Config, readings: list[dict]) -> list[tuple[str, params.Config]]:
    """(name, tree) of the base and of each reading, every tree and its arenas checked before any work.

    A reading whose tree is one already planned (a change to the base's own value, or two sets of changes
    that give the same tree) runs once, under the first name; ``same_trees`` names what was dropped.
    """
    return _plan(base, readings)[0]


def same_trees(base: params.Config, readings: list[dict]) -> dict[str, str]:
    """{dropped reading: the planned reading with the same tree}."""
    return _plan(base, readings)[1]


def _plan(base: params.Config, readings: list[dict]) -> tuple[list[tuple[str, params.Config]], dict[str, str]]:
    out, first, dropped = [], {}, {}
    for changes in [{}, *readings]:
        name = reading_name(changes)
        config = base.with_values(changes)
        if config in first:  # the whole tree: a frozen dataclass, compared field by field
            if name != first[config]:
                dropped[name] = first[config]
            continue
        first[config] = name
        check_config(config)
        out.append((name, config))
    return out, dropped


def report_screen(out) -> dict:
    """Rebuilds screen.md, screen.csv and screen.png from the readings a screen folder holds, running nothing."""
    out = Path(out)
    base = params.read_folder_config(out / "config.toml", todo=CONFIG_REMEDY)
    entries = json.loads((out / "readings.json").read_text())
    rows = []
    for e in entries:
        folder = out / e["folder"]
        files = sorted(folder.glob("runs/*/*/run*.npz")) if folder.is_dir() else []
        config = (params.read_folder_config(folder / "config.toml", todo=CONFIG_REMEDY)
                  if (folder / "config.toml").is_file() else None)
        if config is None or not files:
            c = base.with_values({k: params.parse_value(k, v) for k, v in e["changes"].items()})
            why = (folder / NOT_RUN).read_text().strip() if (folder / NOT_RUN).is_file() else "not run yet"
            rows.append(failed(e["name"], c, why, base=base))
            continue
        results = [load_result(f, config.experiment.measure, config=config) for f in files]
        rows.append(summarise(e["name"], config, results, base=base, phase1_root=out / "phase1" / _key_hash(config)))
    write_screen(rows, out)
    return {"rows": rows}


def run_screen(base: params.Config, readings: list[dict], out, *, executor, progress: bool = True) -> dict:
    """Runs (or resumes) every reading into ``out``; writes screen.csv, screen.md, screen.png; returns the rows."""
    out = Path(out)
    todo = plan(base, readings)
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "config.toml", params.to_toml(base, title="the screen's base reading"))
    write_text(out / "readings.json", json.dumps([{"name": n, "changes": {k: _text(v) for k, v in _diff(base, c).items()},
                                                   "folder": f"readings/{_folder(n)}"} for n, c in todo], indent=1) + "\n")
    rows = []
    for name, config in todo:
        sub = out / "readings" / _folder(name)
        p1_root = out / "phase1" / _key_hash(config)
        try:
            r = reproduce(config, sub, executor=executor, resume=True, progress=progress, phase1_root=p1_root,
                          references_root=out / "references")
        except BadFile:
            raise  # a damaged file of the screen's folder stops the screen, naming it
        except ValueError as e:
            # a reading the controller cannot run (e.g. more clusters than it holds) is a finding, not a stop
            write_text(sub / NOT_RUN, str(e) + "\n")
            rows.append(failed(name, config, str(e), base=base))
            continue
        if (sub / NOT_RUN).exists():
            (sub / NOT_RUN).unlink()
        rows.append(summarise(name, config, r["results"], base=base, phase1_root=p1_root))
    write_screen(rows, out)
    return {"rows": rows}


def failed(name: str, config: params.Config, reason: str, *, base: params.Config) -> dict:
    """The row of a reading that could not run, with the reason."""
    row = {"reading": name, "changes": len(_diff(base, config)), "arena": Path(config.experiment.arenas[0]).stem,
           "measure": config.experiment.measure, "error": reason}
    for c in COLUMNS:
        row.setdefault(c, float("nan"))
    row.update(n_s=0, n_a=0, pairs=0, explores=False, turns_both_ways=False, leaves_babbling=False, fits_robot=False,
               phase1_runs=0, explores_runs=0, both_ways_runs=0, pinned_runs=0,
               departures=len(departures(config)), departed=" ".join(departures(config)))
    return row


def _diff(base: params.Config, config: params.Config) -> dict:
    return {k: config.get(k) for k in base.diff(config)}


def summarise(name: str, config: params.Config, results, *, base: params.Config, phase1_root=None) -> dict:
    """The screen's figures of one reading (its first arena), and the rule's verdicts on them; ``phase1_root``, the
    folder of its phase-1 runs (:func:`evite.experiment.phase1_outcomes.phase1_rows`: without it, rules 1 and 2
    read the pooled Curiosity p1 and no archive)."""
    arena = Path(config.experiment.arenas[0]).stem
    by = {}
    for r in results:
        if r.arena == arena:
            by.setdefault(r.method, []).append(r)
    row = {"reading": name, "changes": len(_diff(base, config)), "arena": arena, "measure": config.experiment.measure}
    for m in SCREEN_METHODS:
        runs = by.get(m, [])
        p1 = np.concatenate([r.p1 for r in runs]) if runs else np.array([])
        coll = np.concatenate([r.collisions for r in runs]) if runs else np.array([])
        row[f"{m}_p1_median"] = float(np.median(p1)) if p1.size else float("nan")
        row[f"{m}_collisions"] = float(np.mean(coll)) if coll.size else float("nan")
        if m in CONTROLLER_METHODS and runs:
            modes = np.stack([r.modes for r in runs]).astype(float)  # runs x epochs x 3
            steps = modes.sum(axis=2)
            row[f"{m}_babbling"] = float(modes[:, :, 0].sum() / steps.sum())
            tail = max(1, modes.shape[1] // 10)
            row[f"{m}_babbling_last"] = float(modes[:, -tail:, 0].sum() / steps[:, -tail:].sum())
            firsts = []
            for run in modes:
                left = np.nonzero(run[:, 1] + run[:, 2] > 0)[0]
                firsts.append(int(left[0]) if left.size else -1)
            filled = [f for f in firsts if f >= 0]
            row[f"{m}_windows_fill_epoch"] = float(np.median(filled)) if len(filled) == len(firsts) else -1.0
    # what the robot does (evite.experiment.mechanism): medians over the runs
    for m in SCREEN_METHODS:
        figs = [mechanism.run_figures(r.motion, r.p1_run, config.sim.steps) for r in by.get(m, []) if r.motion]
        for key in MECHANISM_FIGURES:
            values = np.array([f[key] for f in figs], dtype=float)
            row[f"{m}_{key}"] = float(np.nanmedian(values)) if (~np.isnan(values)).any() else float("nan")
    ctl = by.get("evite") or by.get("im") or []
    row["n_s"] = int(ctl[0].n_s) if ctl else 0
    row["n_a"] = int(ctl[0].n_a) if ctl else 0
    row["pairs"] = row["n_s"] * row["n_a"]
    # rules 1 and 2, run by run: each phase-1 run's Curiosity against random actions, and its archive's actions
    p1_rows = []
    if phase1_root is not None:
        p1_rows = [r for r in phase1_rows(config, Path(phase1_root), results) if r["arena"] == arena]
    row["phase1_runs"] = len(p1_rows)
    row["explores_runs"] = sum(bool(r["explores"]) for r in p1_rows)
    row["both_ways_runs"] = sum(r["left"] > 0 and r["right"] > 0 for r in p1_rows)
    row["pinned_runs"] = sum(bool(r["pinned"]) for r in p1_rows)
    if p1_rows:
        row["explores"] = bool(row["explores_runs"] >= MOST * len(p1_rows))
        row["turns_both_ways"] = bool(row["both_ways_runs"] >= MOST * len(p1_rows))
    else:
        row["explores"] = bool(row["curiosity_p1_median"] >= EXPLORES_P1
                               and row["curiosity_p1_median"] > row["random_p1_median"])
        row["turns_both_ways"] = False
    row["leaves_babbling"] = bool(all(row.get(f"{m}_babbling_last", 1.0) < BABBLING_LEFT for m in CONTROLLER_METHODS))
    row["fits_robot"] = bool(0 < row["pairs"] <= ROBOT_PAIRS)
    row["departures"] = len(departures(config))
    row["departed"] = " ".join(departures(config))
    row["error"] = ""
    return row


#: the mechanism figures a screen row keeps per method (evite.experiment.mechanism.run_figures)
MECHANISM_FIGURES = ("top_state_share", "net_cm_per_100", "p1_run_10")


def choose(rows: list[dict]) -> tuple[str | None, list[dict]]:
    """The rule of the third round (docs/history/fidelity.md): the readings that pass rules 1 (Curiosity explores on most
    phase-1 runs), 2 (K turns both ways on most phase-1 runs), 3 (phase 2 leaves babbling) and 4 (the tables fit
    the robot) are the candidates; when none passes all four, those that pass the most of them, taken in that
    order. Among the candidates: the fewest departures from the text, then the fewest changed fields from the
    base, then the highest sum of IM's and EvITE's p1 medians.

    Returns:
        (the chosen reading's name or None, the candidates in the rule's order)
    """
    ran = [r for r in rows if not r.get("error")]
    if not ran:
        return None, []
    passes = [(r["explores"], r.get("turns_both_ways", False), r["leaves_babbling"], r["fits_robot"]) for r in ran]
    best = max(passes)  # all four first, then the most rules passed in the order 1, 2, 3, 4
    candidates = [r for r, p in zip(ran, passes) if p == best]
    candidates.sort(key=lambda r: (r["departures"], r["changes"], -(r["im_p1_median"] + r["evite_p1_median"])))
    return candidates[0]["reading"], candidates


COLUMNS = ["reading", "changes", "arena", "curiosity_p1_median", "curiosity_collisions", "im_p1_median", "im_collisions",
           "im_babbling", "im_babbling_last", "im_windows_fill_epoch", "evite_p1_median", "evite_collisions",
           "evite_babbling", "evite_babbling_last", "evite_windows_fill_epoch", "braitenberg_p1_median",
           "braitenberg_collisions", "random_p1_median", "random_collisions",
           "measure", "im_top_state_share", "evite_top_state_share", "im_net_cm_per_100", "evite_net_cm_per_100",
           "curiosity_net_cm_per_100", "braitenberg_net_cm_per_100", "im_p1_run_10", "evite_p1_run_10",
           "n_s", "n_a", "pairs", "phase1_runs", "explores_runs", "both_ways_runs", "pinned_runs", "explores",
           "turns_both_ways", "leaves_babbling", "fits_robot", "departures", "departed", "error"]


def _cell(v) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "" if np.isnan(v) else (f"{v:.3f}" if abs(v) < 1 and v != 0 else f"{v:.0f}" if v.is_integer() else f"{v:.1f}")
    return str(v)


def _percent(v) -> str:
    return "" if isinstance(v, float) and np.isnan(v) else f"{100 * v:.0f} %"


def _measure(row: dict) -> str:
    return row.get("measure", "")


def _csv(v) -> str:
    text = _cell(v)
    return '"' + text.replace('"', "'") + '"' if ("," in text or '"' in text) else text


def write_screen(rows: list[dict], out: Path) -> None:
    csv = ",".join(COLUMNS) + "\n" + "".join(",".join(_csv(r.get(c, "")) for c in COLUMNS) + "\n" for r in rows)
    write_text(out / "screen.csv", csv)
    head = ["reading", "Curiosity p1", "Curiosity coll.", "IM p1", "IM coll.", "IM babbling (last 10 %)",
            "IM windows fill", "EvITE p1", "EvITE coll.", "EvITE babbling (last 10 %)", "EvITE windows fill",
            "Braitenberg p1", "random p1", "IM / EvITE p1 after 10 epochs", "IM / EvITE top state",
            "net cm / 100 steps: Curiosity, IM, EvITE, Braitenberg", "n_s x n_a", "Curiosity explores (runs)",
            "K turns both ways (runs)", "leaves babbling", "fits robot", "departures"]
    md = ["| " + " | ".join(head) + " |", "| --- | " + " | ".join("---:" for _ in head[1:]) + " |"]
    for r in rows:
        if r.get("error"):
            md.append(f"| `{r['reading']}` | not run: {r['error']} |" + " |" * (len(head) - 2))
            continue

        def fill(m):
            e = r.get(f"{m}_windows_fill_epoch", -1.0)
            return "never" if e < 0 else f"{e:.0f}"
        md.append("| " + " | ".join([
            f"`{r['reading']}`", _cell(r["curiosity_p1_median"]), _cell(r["curiosity_collisions"]),
            _cell(r["im_p1_median"]), _cell(r["im_collisions"]),
            f"{100 * r['im_babbling']:.0f} % ({100 * r['im_babbling_last']:.0f} %)", fill("im"),
            _cell(r["evite_p1_median"]), _cell(r["evite_collisions"]),
            f"{100 * r['evite_babbling']:.0f} % ({100 * r['evite_babbling_last']:.0f} %)", fill("evite"),
            _cell(r["braitenberg_p1_median"]), _cell(r["random_p1_median"]),
            f"{_cell(r['im_p1_run_10'])} / {_cell(r['evite_p1_run_10'])}",
            f"{_percent(r['im_top_state_share'])} / {_percent(r['evite_top_state_share'])}",
            ", ".join(_cell(r[f"{m}_net_cm_per_100"]) for m in ("curiosity", "im", "evite", "braitenberg")),
            f"{r['n_s']} x {r['n_a']} = {r['pairs']}",
            f"{_cell(r['explores'])} ({r.get('explores_runs', 0)} of {r.get('phase1_runs', 0)})",
            f"{_cell(r.get('turns_both_ways', False))} ({r.get('both_ways_runs', 0)} of {r.get('phase1_runs', 0)})",
            _cell(r["leaves_babbling"]), _cell(r["fits_robot"]),
            f"{r['departures']}" + (f" ({r['departed']})" if r["departed"] else "")]) + " |")
    chosen, candidates = choose(rows)
    measures = sorted({_measure(r) for r in rows} - {""})
    note = (f"\np1: median over every epoch of every run, in {rows[0]['arena'] if rows else ''}, under the measure "
            f"{', '.join(measures)}; coll.: collision steps per epoch; babbling: share of steps over the run (over its "
            f"last tenth); windows fill: the median epoch (from 0) with a first step out of babbling; p1 after 10 "
            f"epochs: squares covered since the run began; top state: the share of steps in the EvITE controller's "
            f"most visited sensor state; net cm / 100 steps: the net displacement per 100-step window (medians over "
            f"runs). Curiosity explores: in at least {MOST:.0%} of the phase-1 runs, the run's Curiosity p1 median "
            f"is >= {EXPLORES_P1} and above random actions' (the runs that do, of the phase-1 runs); K turns both "
            f"ways: in at least {MOST:.0%} of them, K's action clusters hold one turning left and one turning right; "
            f"leaves babbling: IM's and EvITE's last-tenth babbling share < {BABBLING_LEFT}; fits robot: n_s x n_a "
            f"<= {ROBOT_PAIRS}; departures: the fields whose values depart from the paper's text.\n")
    if chosen is not None:
        order = ", ".join(f"`{c['reading']}`" for c in candidates[:5])
        note += (f"\nBy the rule (docs/fidelity.md): **`{chosen}`**. Candidates in the rule's order: {order}"
                 f"{' ...' if len(candidates) > 5 else ''}.\n")
    write_text(out / "screen.md", "\n".join(md) + "\n" + note)
    _figure(rows, out / "screen.png")


def _short(name: str) -> str:
    return "+".join(part.split(".", 1)[-1] for part in name.split("+"))


def _figure(rows: list[dict], path: Path) -> None:
    from matplotlib.figure import Figure  # imported here: matplotlib takes most of a second

    # the fields' last names are unique in the tree: the short labels say the same
    names = [_short(r["reading"]) + (" (not run: too many clusters)" if r.get("error") else "") for r in rows]
    y = np.arange(len(rows))
    fig = Figure(figsize=(11, 0.35 * len(rows) + 1.6), dpi=100)
    ax, bx = fig.subplots(1, 2, sharey=True, gridspec_kw={"width_ratios": [3, 1.2]})
    width = 0.16
    for k, (m, label) in enumerate((("curiosity", "Curiosity"), ("im", "IM"), ("evite", "EvITE"),
                                    ("braitenberg", "Braitenberg"), ("random", "random actions"))):
        ax.barh(y + (k - 2) * width, [r[f"{m}_p1_median"] for r in rows], height=width, label=label,
                color=_COLOURS[m])
    ax.axvline(EXPLORES_P1, color="k", lw=0.8, ls="--")
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    measures = sorted({_measure(r) for r in rows} - {""})
    ax.set_xlabel(f"p1 median ({', '.join(MEASURE_NAMES[m] for m in measures)})")
    ax.legend(fontsize=7, loc="lower right")
    for k, (m, label) in enumerate((("im", "IM"), ("evite", "EvITE"))):
        bx.barh(y + (k - 0.5) * 0.35, [100 * r[f"{m}_babbling_last"] for r in rows], height=0.35, label=label,
                color=_COLOURS[m])
    bx.axvline(100 * BABBLING_LEFT, color="k", lw=0.8, ls="--")
    bx.set_xlabel("babbling share, last tenth (%)")
    bx.set_xlim(0, 100)
    bx.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save_png(fig, path)
