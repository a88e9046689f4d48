"""A hung test fails at its timeout, named, instead of holding the suite until CI's limit (docs/testing.md)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_every_python_test_has_a_timeout_and_a_hung_one_fails_at_it_named(pytestconfig, tmp_path):
    # the suite's own default (pyproject.toml), then a test that hangs, run by the same pytest and plugin
    assert float(pytestconfig.getini("timeout")) > 0, "pyproject.toml sets no pytest timeout"
    (tmp_path / "test_hang.py").write_text("import time\n\n\ndef test_that_hangs():\n    time.sleep(3600)\n")
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-o", "timeout=2",
                        "test_hang.py"], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "Timeout" in r.stdout and "FAILED test_hang.py::test_that_hangs" in r.stdout, r.stdout


def test_every_cpp_test_has_a_timeout(tmp_path):
    # the C++ tests of a configured build: make test's and make check's build/cpp-asan, or one configured here
    # (configuring is enough: ctest lists the tests without building them)
    build = ROOT / "build" / "cpp-asan"
    if not (build / "CTestTestfile.cmake").is_file():
        build = tmp_path / "cpp"
        subprocess.run(["cmake", "-S", ROOT, "-B", build, "-DEVITE_BUILD_TESTS=ON", "-DEVITE_BUILD_PYTHON=OFF"],
                       capture_output=True, text=True, timeout=300, check=True)
    r = subprocess.run(["ctest", "--show-only=json-v1"], capture_output=True, text=True, timeout=120, cwd=build,
                       check=True)
    tests = json.loads(r.stdout)["tests"]
    assert tests
    untimed = [t["name"] for t in tests if not any(p["name"] == "TIMEOUT" and float(p["value"]) > 0
                                                    for p in t.get("properties", []))]
    assert untimed == [], f"C++ tests without a TIMEOUT property: {untimed}"
