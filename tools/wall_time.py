"""Times a command once as a whole process and records the figure that the README and docs/testing.md quote.

    python tools/wall_time.py --what "make run" --load idle -- make run

The record (``docs/results/wall-times.toml`` unless ``--record`` says) holds one row per measurement: what was timed,
the command, the seconds, the day, the machine (its processor's name and core count) and the load beside it, as the
person measuring gives it ("idle", "beside two test jobs"). A new measurement drops the rows of the same ``what`` and
``load`` measured on another day, so that the docs quote one day's figures; rows of the same day are kept. The
command's own output goes where it would without this tool, and a command that fails records nothing and exits with
its status. The file is written atomically. ``make docs`` rebuilds the regions that quote it.
"""

from __future__ import annotations

import argparse
import datetime
import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "docs" / "results" / "wall-times.toml"
HEADER = "# evite-wall-times-1: wall times measured by tools/wall_time.py, quoted by make docs\n"
COLUMNS = ("what", "load", "seconds", "date", "machine", "command")


def machine() -> str:
    """The processor's name as /proc/cpuinfo gives it, and the cores this process may use."""
    name = "unknown processor"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                name = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{len(os.sched_getaffinity(0))}-core {name}"


def read_record(path: Path) -> list[dict]:
    if not path.exists():
        return []
    try:
        rows = tomllib.loads(path.read_text(encoding="utf-8")).get("time", [])
    except tomllib.TOMLDecodeError as e:
        raise SystemExit(f"wall_time: {path}: not TOML ({e})") from None
    for k, row in enumerate(rows):
        missing = [c for c in COLUMNS if c not in row]
        if missing:
            raise SystemExit(f"wall_time: {path}: row {k + 1} lacks {', '.join(missing)}")
    return rows


def _toml_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def write_record(path: Path, rows: list[dict]) -> None:
    parts = [HEADER]
    for row in rows:
        parts.append("\n[[time]]\n")
        for c in COLUMNS:
            v = row[c]
            parts.append(f"{c} = {v!r}\n" if c == "seconds" else f"{c} = {_toml_string(str(v))}\n")
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write("".join(parts))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def added(rows: list[dict], row: dict) -> list[dict]:
    """The record with a new row: the rows of the same what and load from other days dropped."""
    kept = [r for r in rows if not (r["what"] == row["what"] and r["load"] == row["load"] and r["date"] != row["date"])]
    return kept + [row]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Time a command once and record its wall time for the docs.")
    ap.add_argument("--what", required=True, help='the name the docs quote it by, e.g. "make run"')
    ap.add_argument("--load", required=True, help='what ran beside it: "idle", "beside two test jobs"')
    ap.add_argument("--record", type=Path, default=RECORD, help="the TOML record (default: %(default)s)")
    ap.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND ARGS...")
    args = ap.parse_args(argv)
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        ap.error("give the command to time after --")
    rows = read_record(args.record)  # a damaged record is refused before the command runs
    start = time.perf_counter()
    status = subprocess.call(command)
    seconds = round(time.perf_counter() - start, 1)
    if status != 0:
        print(f"wall_time: {' '.join(command)} exited with {status}; nothing recorded", file=sys.stderr)
        return status
    row = {"what": args.what, "load": args.load, "seconds": seconds, "date": datetime.date.today().isoformat(),
           "machine": machine(), "command": " ".join(command)}
    write_record(args.record, added(rows, row))
    print(f"wall_time: {args.what}, {args.load}: {seconds} s (recorded in {args.record})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
