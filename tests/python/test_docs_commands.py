"""Every `evite` command line the reference docs show names a subcommand that exists and only flags that
subcommand takes: a renamed or removed flag fails here, not in a reader's shell. The history (docs/history/) and
the results page, which quote commands as they ran on their day, are left out."""

import argparse
import re
import shlex
from pathlib import Path

import pytest

from evite.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = [ROOT / "README.md", *sorted(p for p in (ROOT / "docs").glob("*.md") if p.name != "results.md")]
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.M | re.S)
SPAN = re.compile(r"`([^`\n]+)`")
COMMAND = re.compile(r"\s*(?:\$ )?evite ([a-z][a-z0-9-]*)(.*)")


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def _flags(parser: argparse.ArgumentParser) -> set[str]:
    """The flags of a parser and of its subcommands' parsers (``evite table show`` is read as ``table``'s)."""
    out = set()
    for a in parser._actions:
        out.update(a.option_strings)
        if isinstance(a, argparse._SubParsersAction):
            for sub in a.choices.values():
                out |= _flags(sub)
    return out


def commands(text: str):
    """The (subcommand, rest of the line) of every `evite ...` line of a code block and inline code span."""
    spans = [line for block in FENCE.findall(text) for line in block.replace("\\\n", " ").splitlines()]
    spans += SPAN.findall(FENCE.sub("", text))
    for s in spans:
        if m := COMMAND.match(s):
            yield m.group(1), m.group(2)


def problems(paths) -> list[str]:
    """What is stale in the commands the documents at ``paths`` show: a subcommand that does not exist (in a line
    that gives flags), a flag its parser does not take."""
    subs = _subparsers(build_parser())
    bad = []
    for path in paths:
        for command, rest in commands(Path(path).read_text(encoding="utf-8")):
            if command not in subs:
                if "--" in rest:  # without a flag it may quote output (a progress bar's "evite in easy")
                    bad.append(f"{path}: evite {command}: no such command")
                continue
            known = _flags(subs[command])
            try:
                words = shlex.split(rest.split(" #", 1)[0].replace("\\", " "))
            except ValueError:  # a quote the span or line leaves open
                words = rest.split()
            bad += [f"{path}: evite {command} {w.split('=', 1)[0]}: no such flag" for w in words
                    if re.fullmatch(r"--[a-z][a-z0-9-]*", w.split("=", 1)[0]) and w.split("=", 1)[0] not in known]
    return bad


def test_the_docs_show_commands_to_check():
    found = [c for p in REFERENCE for c, _ in commands(p.read_text(encoding="utf-8"))]
    assert len(found) >= 30 and set(found) >= {"reproduce", "evolve", "probe", "screen", "replay", "report"}


def test_every_command_the_reference_docs_show_takes_the_flags_they_give():
    assert problems(REFERENCE) == []


@pytest.mark.parametrize("doc, wrong", [
    ("```\nevite reproduce --preset quick --epoch 5 --out x\n```\n", "evite reproduce --epoch: no such flag"),
    ("run `evite reproduc --out x` first\n", "evite reproduc: no such command"),
    ("```\nevite probe out/p1 --spaces raw \\\n  --out x --world 2   # the probe\n```\n", "evite probe --world: no such flag"),
])
def test_a_stale_flag_or_command_is_found(tmp_path, doc, wrong):
    path = tmp_path / "d.md"
    path.write_text(f"evite reproduces the paper (prose, not a command).\n\n{doc}")
    assert problems([path]) == [f"{path}: {wrong}"]
