"""Where a simulation step's time goes: `perf record` of a command, its samples sorted into the parts of a step.

    python tools/profile.py [--freq HZ] [--out FILE.data] -- COMMAND ARGS...

It runs COMMAND under `perf record --call-graph dwarf` and prints one markdown table: each part's share of the
samples taken inside the step loop (run_epoch or run_together, cpp/sim/runner.cpp), and the share of all samples
outside it (Python, imports, loading tables, writing results). A sample is put in the first part below whose
frames its call stack holds, inlined frames included:

    rays          World::ray_distances: the broadphase query, Box2D's ray casts and their loop
    noise         WorldRng::normal: the IR and motor noise's draws
    box2d: broadphase  b2World::Step's proxies and pairs (b2BroadPhase, b2DynamicTree, SynchronizeFixtures)
    box2d: contacts    b2World::Step's narrow phase (b2ContactManager::Collide, b2Collide*, b2Contact*)
    box2d: solver      the rest of b2World::Step (islands, velocity and position iterations, its allocator)
    coverage      Coverage: the visit grid
    controller    the robot's controller (EvITE's lookup and update, a network or the Braitenberg rule)
    IR table      the rest of World::sense: the lookup table and the clamp
    world glue    the rest of World::step: wheel speeds to velocities, the contact count
    loop          the rest of the loop: poses, the path's length, recordings

The library's symbols must be there: run it on a build that keeps them (docs/performance.md says how).
"""

from __future__ import annotations

import argparse
import collections
import os
import subprocess
import sys
import tempfile

PARTS = [
    ("rays", ("World::ray_distances", "World::cast")),
    ("noise", ("WorldRng::normal",)),
    ("box2d: broadphase", ("b2BroadPhase", "b2DynamicTree", "SynchronizeFixtures", "FindNewContacts")),
    ("box2d: contacts", ("b2ContactManager::Collide", "b2Collide", "b2Contact", "b2ContactManager::AddPair")),
    ("box2d: solver", ("b2World::Step",)),
    ("coverage", ("Coverage::",)),
    ("controller", ("EviteDriver", "evite::ctl::", "Controller::act", "NeuralController")),
    ("IR table", ("World::sense", "ir_lookup")),
    ("world glue", ("World::step",)),
]
LOOP = ("evite::sim::run_epoch", "evite::sim::run_together")


def samples(script: str):
    """The call stacks of `perf script -F ip,sym` output: one list of symbol names per sample, leaf first."""
    stack: list[str] = []
    for line in script.splitlines():
        if not line.strip():
            if stack:
                yield stack
            stack = []
            continue
        if not line.startswith((" ", "\t")):
            continue  # the sample's header line
        parts = line.split(None, 1)
        stack.append(parts[1] if len(parts) > 1 else "")
    if stack:
        yield stack


def part_of(stack: list[str]) -> str | None:
    """The part of a step a sample's stack belongs to, or None when it was taken outside the step loop."""
    depth = next((k for k, frame in enumerate(stack) if any(loop in frame for loop in LOOP)), None)
    if depth is None:
        return None
    stack = stack[:depth]  # what the loop called: the frames above it (its callers) name no part
    for name, marks in PARTS:
        if any(mark in frame for frame in stack for mark in marks):
            return name
    return "loop"


def table(counts: collections.Counter, outside: int) -> str:
    inside = sum(counts.values())
    total = inside + outside
    lines = ["| part | share of the step loop's samples |", "| --- | ---: |"]
    for name in [p for p, _ in PARTS] + ["loop"]:
        lines.append(f"| {name} | {100.0 * counts[name] / max(inside, 1):.1f} % |")
    lines.append(f"| (samples in the loop / outside it) | {inside} / {outside} ({100.0 * outside / max(total, 1):.1f} % "
                 f"outside) |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    p.add_argument("--freq", type=int, default=400, help="samples per second (perf record -F)")
    p.add_argument("--out", help="keep perf's data file here (default: a temporary file)")
    p.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND ARGS...")
    args = p.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        p.error("give the command to profile after --")
    with tempfile.TemporaryDirectory() as tmp:
        data = args.out or os.path.join(tmp, "perf.data")
        subprocess.run(["perf", "record", "-q", "-F", str(args.freq), "--call-graph", "dwarf,16384", "-o", data,
                        *command], check=True)
        script = subprocess.run(["perf", "script", "-i", data, "-F", "ip,sym"], check=True, capture_output=True,
                                text=True).stdout
    counts: collections.Counter = collections.Counter()
    outside = 0
    for stack in samples(script):
        part = part_of(stack)
        if part is None:
            outside += 1
        else:
            counts[part] += 1
    print(table(counts, outside))
    return 0


if __name__ == "__main__":
    sys.exit(main())
