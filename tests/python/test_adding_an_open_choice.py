"""docs/model.md's "Adding an open choice", done: a field marked open in python/evite/params/tree.py, and nothing
else of the package changed, is an open choice everywhere the project lists them.

A copy of the installed package gets the field docs/model.md adds (``phase1.elite_from``); a fresh interpreter that
imports the copy, and only it, then finds the field among the open choices, in every named reading at its default,
as a flag of every command, in ``evite params``, refused at a value it does not take, and out of the tree's
identity, so that the recorded runs keep their hashes. The other two files the doc names, the code that reads the
field and docs/fidelity.md, hold no list of the open choices to update.
"""

import json
import shutil
import site
import subprocess
import sys
from pathlib import Path

import evite
import evite._core
from evite import params

#: the field docs/model.md adds, as its one line in tree.py
FIELD = ('    elite_from: str = param("parents", "where the ES takes its elite from: its parents, or the best of a '
         'generation", choices=("parents", "offspring"), open=True, absent="parents", added=True)\n')
#: the field it goes after: the last of Phase1Params
ANCHOR = '                         absent="parents")\n'

CHECK = r"""
import json, subprocess, sys
import evite
from evite import params
assert evite.__file__.startswith(sys.argv[1]), evite.__file__
out = {"open": "phase1.elite_from" in params.OPEN_CHOICES,
       "default": params.Config().phase1.elite_from,
       "readings": {name: params.reading_values(name)["phase1.elite_from"] for name in params.READING_NAMES},
       "identity": params.Config().identity(),
       "flag": params.flag("phase1.elite_from")}
try:
    params.Config().with_values({"phase1.elite_from": "nowhere"})
    out["refused"] = ""
except ValueError as e:
    out["refused"] = str(e)
run = lambda *a: subprocess.run([sys.executable, "-S", "-m", "evite", *a], capture_output=True, text=True,
                                check=True).stdout
out["params"] = run("params", "--toml")
out["helps"] = {c: out["flag"] in run(c, "--help") for c in ("reproduce", "evolve", "screen", "sweep")}
print(json.dumps(out))
"""


def _package_copy(root: Path) -> Path:
    """The installed package, copied under root with its compiled core, the field added to its tree."""
    copy = root / "evite"
    for source in evite.__path__:  # an editable install splits the package over two folders
        shutil.copytree(source, copy, dirs_exist_ok=True, ignore=shutil.ignore_patterns("__pycache__"))
    core = Path(evite._core.__file__)
    if not (copy / core.name).exists():
        shutil.copy2(core, copy / core.name)
    tree = copy / "params" / "tree.py"
    text = tree.read_text()
    assert text.count(ANCHOR) == 1, "Phase1Params' last field moved: update ANCHOR"
    tree.write_text(text.replace(ANCHOR, ANCHOR + FIELD))
    return copy


def test_a_field_marked_open_in_the_tree_alone_is_an_open_choice_everywhere(tmp_path):
    _package_copy(tmp_path)
    # -S: no site hook, so no installed copy of evite is found; the libraries come from the site folders by path
    env = {"PYTHONPATH": ":".join([str(tmp_path), *site.getsitepackages()]), "PATH": "/usr/bin:/bin"}
    r = subprocess.run([sys.executable, "-S", "-c", CHECK, str(tmp_path)], capture_output=True, text=True, env=env,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert got["open"] and got["default"] == "parents"
    assert got["readings"] == dict.fromkeys(params.READING_NAMES, "parents")
    assert got["flag"] == "--elite-from" and all(got["helps"].values()), got["helps"]
    assert "elite_from = \"parents\"" in got["params"]
    assert "phase1.elite_from" in got["refused"] and "nowhere" in got["refused"]
    # added at the value runs had before it: the tree's identity, and so every recorded hash, is unchanged
    assert got["identity"] == json.loads(json.dumps(params.Config().identity()))
