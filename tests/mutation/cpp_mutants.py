"""A fixed set of operator mutants of the C++ that computes reported numbers, each run against ctest.

Run by ``make mutate``. The mutants change one operator or constant each, in
the coverage counts (p1, p2 under every measure), the entropies (the
controller's exact c ln c table and its window sums, phase 1's fitness), the
curious score and the choice it drives, the IR table's lookup and its
inverse, and the babbling tests. The source tree is copied to
build/mutate/cpp-src/ and built there as ``make check`` builds it (Debug,
AddressSanitizer and UndefinedBehaviorSanitizer, the C++ tests); for each
mutant one file of the copy is changed, the tests rebuilt, and ctest run
(stopping at the first failure: the tests but the slow ones, then, if they
all pass, every test); then the file is put back.

A mutant whose tests all pass survived. One whose test ran past ctest's
timeout has no verdict (on a loaded machine a timeout says nothing of the
mutant): it is not recorded, so that ``--resume`` runs it again, and the
script exits 1. One that is equivalent to the original
(no test can tell them apart) says why in its entry and is left out of the
score; build/mutate/cpp.md gives the score and every other survivor, and the
script exits 1 when the score is below 90 % or a survivor is not explained.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "build" / "mutate"
SRC = OUT / "cpp-src"
BUILD = OUT / "cpp-build"
RESULTS = OUT / "cpp-results.json"
THRESHOLD = 0.90
JOBS = "2"

COVERAGE = "cpp/sim/coverage.cpp"
ENTROPY = "cpp/controller/include/evite/controller/entropy.hpp"
CONTROLLER = "cpp/controller/include/evite/controller/controller.hpp"
EVALUATION = "cpp/evolution/evaluation.cpp"
IR = "cpp/robot/include/evite/robot/ir.hpp"

#: (what it changes, file, the text as it is, the text the mutant writes, why it is equivalent or None)
MUTANTS = [
    # coverage: the counts behind p1 and p2
    ("coverage", COVERAGE, "if (v == 0) ++p1_;", "if (v != 0) ++p1_;", None),
    ("coverage", COVERAGE, "if (v == 1) ++p2_;", "if (v == 2) ++p2_;", None),
    ("coverage", COVERAGE, "if (v == 0 && ++epochs_[k] == 2) ++p2e_;", "if (v == 0 && ++epochs_[k] == 1) ++p2e_;", None),
    ("coverage", COVERAGE, "if (cumulative_[k] == 0) ++p1r_;", "if (cumulative_[k] == 1) ++p1r_;", None),
    ("coverage", COVERAGE, "if (cumulative_[k] == 1) ++p2r_;", "if (cumulative_[k] == 2) ++p2r_;", None),
    ("coverage", COVERAGE, "const double h2 = radius_ * radius_ - dy * dy;", "const double h2 = radius_ * radius_ + dy * dy;", None),
    ("coverage", COVERAGE, "int a = int(std::ceil((x - h - x0_) / cell_ - 0.5));",
     "int a = int(std::ceil((x - h - x0_) / cell_ + 0.5));", None),
    ("coverage", COVERAGE, "*hi = std::min(b, n_ - 1);", "*hi = std::min(b, n_ - 2);", None),
    ("coverage", COVERAGE, "if (!(c >= 0 && c < n_ && r >= 0 && r < n_)) return -1;",
     "if (!(c > 0 && c < n_ && r >= 0 && r < n_)) return -1;", None),
    ("coverage", COVERAGE, "if (sq != centre_square_ && sq >= 0) {", "if (sq >= 0) {", None),
    ("coverage", COVERAGE, "if (r == 1) ++p2rc_;", "if (r == 0) ++p2rc_;", None),
    ("coverage", COVERAGE, "for (int col = lo, end = std::min(hi, olo - 1); col <= end; ++col) visit(row, col);",
     "for (int col = lo, end = std::min(hi, olo); col <= end; ++col) visit(row, col);", None),
    # entropy: the c ln c table, a window's entropy from its sum, the sums' updates, phase 1's entropies
    ("entropy", ENTROPY, "sum = sum + term / static_cast<double>(2 * k + 1);",
     "sum = sum + term / static_cast<double>(2 * k + 2);", None),
    ("entropy", ENTROPY, "return static_cast<std::int64_t>(v + 0.5);", "return static_cast<std::int64_t>(v);", None),
    ("entropy", ENTROPY, "std::int64_t num = table[n] - clogc_sum;", "std::int64_t num = table[n] + clogc_sum;", None),
    ("entropy", CONTROLLER, "sum += kClogc[c - 1] - kClogc[c];", "sum += kClogc[c] - kClogc[c - 1];", None),
    ("entropy", EVALUATION, "h -= p * std::log(p);", "h += p * std::log(p);", None),
    ("entropy", EVALUATION, "if (k < keys.size() && keys[k] == keys[k - 1]) {",
     "if (k < keys.size() && keys[k] != keys[k - 1]) {", None),
    ("entropy", EVALUATION, "(uint64_t(uint32_t(sensor_labels[t])) << 32) | uint64_t(uint32_t(motor_labels[t]))",
     "(uint64_t(uint32_t(sensor_labels[t])) << 32) & uint64_t(uint32_t(motor_labels[t]))", None),
    ("entropy", EVALUATION, "return label_entropy(sensor_labels, n) + label_entropy(motor_labels, n);",
     "return label_entropy(sensor_labels, n) - label_entropy(motor_labels, n);", None),
    # the curious score (1 - alpha) Q + alpha (1 - Pr(stay)) and the choice it drives
    ("curious score", CONTROLLER,
     "return one_minus_alpha_ * q(i, j) + params_.alpha * (1.0f - stay_probability(i, j));",
     "return one_minus_alpha_ * q(i, j) - params_.alpha * (1.0f - stay_probability(i, j));", None),
    ("curious score", CONTROLLER, "one_minus_alpha_ = 1.0f - p.alpha;", "one_minus_alpha_ = 1.0f + p.alpha;", None),
    ("curious score", CONTROLLER, "[](float a, float b) { return a > b; }", "[](float a, float b) { return a < b; }", None),
    ("curious score", CONTROLLER, "if (k == i) ++stay_count_[p];", "if (k != i) ++stay_count_[p];", None),
    ("curious score", CONTROLLER, "return n_ties == 1 ? ties[0] : ties[rng_.below(static_cast<std::uint32_t>(n_ties))];",
     "return n_ties == 1 ? ties[0] : ties[0];", None),
    ("curious score", CONTROLLER, "} else if (rng_.uniform01() < params_.curious_probability) {",
     "} else if (rng_.uniform01() > params_.curious_probability) {", None),
    # the IR table: a distance's reading and noise, a reading's distance
    ("IR table", IR, "const double t = (distance - c.distance[k - 1]) / (c.distance[k] - c.distance[k - 1]);",
     "const double t = (distance - c.distance[k - 1]) / (c.distance[k] + c.distance[k - 1]);", None),
    ("IR table", IR, "*value = c.value[k - 1] + t * (c.value[k] - c.value[k - 1]);",
     "*value = c.value[k] + t * (c.value[k] - c.value[k - 1]);", None),
    ("IR table", IR, "*noise_fraction = c.noise[k - 1] + t * (c.noise[k] - c.noise[k - 1]);",
     "*noise_fraction = c.noise[k - 1] - t * (c.noise[k] - c.noise[k - 1]);", None),
    ("IR table", IR, "return d0 + (v0 - raw) / (v0 - v1) * (d1 - d0);", "return d0 - (v0 - raw) / (v0 - v1) * (d1 - d0);", None),
    # the babbling tests: all_below, some_untried, sum_below
    ("babbling", CONTROLLER, "bool babbling(int i) const { return babble_count_[i] < babble_target_; }",
     "bool babbling(int i) const { return babble_count_[i] <= babble_target_; }", None),
    ("babbling", CONTROLLER, "babble_target_ = static_cast<std::uint32_t>(n_a);",
     "babble_target_ = static_cast<std::uint32_t>(n_a - 1);", None),
    ("babbling", CONTROLLER, "count_at_ = 0;\n        babble_target_ = p.babble_threshold;",
     "count_at_ = 1;\n        babble_target_ = p.babble_threshold;", None),
    ("babbling", CONTROLLER, "if (count_at_ == 0 || size_[p] == count_at_) ++babble_count_[i];",
     "if (count_at_ == 0 && size_[p] == count_at_) ++babble_count_[i];", None),
    ("babbling", CONTROLLER, "if (p->babble_threshold == 0) p->babble_threshold = p->lam;",
     "if (p->babble_threshold == 0) p->babble_threshold = p->lam - 1;", None),
]


def run(cmd: list[str], *, timeout: float | None = None) -> bool:
    """Whether the command succeeded (its output to build/mutate/cpp.log)."""
    with open(OUT / "cpp.log", "a") as log:
        log.write(f"$ {' '.join(cmd)}\n")
        log.flush()
        try:
            return subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, timeout=timeout).returncode == 0
        except subprocess.TimeoutExpired:
            return False


def copy_sources() -> None:
    """The tracked files of the tree (as they are in the work tree) to build/mutate/cpp-src."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, check=True).stdout.decode().split("\0")
    for f in files:
        if f and (ROOT / f).is_file():
            dest = SRC / f
            dest.parent.mkdir(parents=True, exist_ok=True)
            if not dest.is_file() or dest.read_bytes() != (ROOT / f).read_bytes():
                shutil.copyfile(ROOT / f, dest)  # a changed file gets a new time, an unchanged one keeps its own


class TimedOut(Exception):
    """A test ran past ctest's timeout: on a loaded machine that says nothing of the mutant, so it has no verdict."""


def build_and_test() -> bool:
    """Rebuilds the copy and runs ctest on it, the tests but the slow ones first: whether every test passed. Raises
    TimedOut when a test failed by running past the timeout."""
    ctest = ["ctest", "--test-dir", str(BUILD), "-j", JOBS, "--stop-on-failure", "--timeout", "600"]
    start = (OUT / "cpp.log").stat().st_size
    passed = run(["cmake", "--build", str(BUILD), "-j", JOBS]) and run([*ctest, "-LE", "slow"]) and run(ctest)
    with open(OUT / "cpp.log", "rb") as log:
        log.seek(start)
        if not passed and b"***Timeout" in log.read():
            raise TimedOut
    return passed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", type=int, nargs="+", metavar="K", help="run only these mutants (their numbers in the report)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the verdicts of the last run's mutants whose file has not changed since")
    ap.add_argument("--again", action="store_true", help="as --resume, but run again the mutants that survived")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "cpp.log").write_text("")
    known = json.loads(RESULTS.read_text()) if (args.resume or args.again) and RESULTS.is_file() else {}
    if args.again:
        known = {key: verdict for key, verdict in known.items() if verdict[0]}  # the killed ones only
    t0 = time.time()
    copy_sources()
    try:
        ready = run(["cmake", "-S", str(SRC), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Debug", "-DEVITE_SANITIZE=ON",
                     "-DEVITE_BUILD_TESTS=ON", "-DEVITE_BUILD_PYTHON=OFF"]) and build_and_test()
    except TimedOut:
        raise SystemExit("a test of the unmutated tree ran past its timeout (is the machine loaded?): see "
                         "build/mutate/cpp.log") from None
    if not ready:
        raise SystemExit("the unmutated tree does not build or pass ctest: see build/mutate/cpp.log")
    rows, survivors, timed_out = [], [], []
    chosen = [k for k in range(1, len(MUTANTS) + 1) if not args.only or k in args.only]
    for k in chosen:
        area, file, before, after, equivalent = MUTANTS[k - 1]
        path = SRC / file
        original = path.read_text()
        if original.count(before) != 1:
            raise SystemExit(f"mutant {k}: '{before}' is in {file} {original.count(before)} times (once expected): "
                             "the source changed, so the mutant must too")
        key = hashlib.sha256(f"{file}\0{before}\0{after}\0{original}".encode()).hexdigest()
        t = time.time()
        if key in known:
            killed, seconds = known[key]
        else:
            try:
                path.write_text(original.replace(before, after))
                killed = not build_and_test()
            except TimedOut:
                killed = None  # no verdict: not recorded, so that --resume runs it again
            finally:
                path.write_text(original)
            seconds = time.time() - t
            if killed is not None:
                known[key] = (killed, seconds)
                RESULTS.write_text(json.dumps(known))
        if killed is None:
            verdict = "timed out"
            timed_out.append(k)
        else:
            verdict = "killed" if killed else ("equivalent" if equivalent else "survived")
        rows.append((k, area, file, before, after, verdict, seconds, equivalent or ""))
        if verdict == "survived":
            survivors.append(k)
        print(f"{k:2d} {area}: {verdict} ({seconds:.0f} s)", flush=True)
    run(["cmake", "--build", str(BUILD), "-j", JOBS])  # the copy as it is, built again
    counted = [r for r in rows if r[5] in ("killed", "survived")]
    score = sum(r[5] == "killed" for r in counted) / len(counted) if counted else 1.0
    lines = ["# Mutation testing: the C++ mutant set", "",
             f"{sum(r[5] == 'killed' for r in rows)} killed, {sum(r[5] == 'equivalent' for r in rows)} equivalent, "
             f"{len(survivors)} survived of {len(rows)}: score {100 * score:.1f} % "
             f"(each mutant's build and ctest, in the seconds column, add up to {sum(r[6] for r in rows) / 60:.0f} "
             f"minutes; this run took {(time.time() - t0) / 60:.0f})"
             + (f"; {len(timed_out)} timed out, without a verdict (--resume runs them again)" if timed_out else ""), "",
             "| # | area | file | mutant | verdict | why it is equivalent | seconds |",
             "| ---: | --- | --- | --- | --- | --- | ---: |"]
    for k, area, file, before, after, verdict, secs, why in rows:
        change = f"`{' '.join(before.split())}` → `{' '.join(after.split())}`".replace("|", "\\|")
        lines.append(f"| {k} | {area} | {Path(file).name} | {change} | {verdict} | {why} | {secs:.0f} |")
    text = "\n".join(lines) + "\n"
    (OUT / "cpp.md").write_text(text)
    print(text)
    return 1 if score < THRESHOLD or survivors or timed_out else 0


if __name__ == "__main__":
    sys.exit(main())
