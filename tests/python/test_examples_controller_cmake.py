"""examples/controller_cmake, a user's CMake project on the installed controller package: find_package(evite CONFIG)
and evite::controller build a program that loads a table file learned by a real run and chooses, step by step, the
wheel speeds evite-controller chooses; under the Cortex-M4 toolchain the same targets build the robot's side with
the embedded build's flags, no allocator and no exception referenced."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from evite.evolution.archive import load_archive

pytestmark = pytest.mark.slow

EXAMPLE = ROOT / "examples" / "controller_cmake"


def _run(args, **kw):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=600, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, args))}:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
    return r


@pytest.fixture(scope="module")
def cmake_dir():
    """The installed package's CMake folder, as `evite cmake-dir` gives it."""
    found = Path(_run([Path(sys.executable).parent / "evite", "cmake-dir"]).stdout.strip())
    assert (found / "eviteConfig.cmake").is_file() and (found.parent.parent.parent / "include" / "evite").is_dir()
    return found


def test_a_program_on_the_installed_package_acts_as_the_standalone_binary(small_reproduction, tmp_path, cmake_dir,
                                                                          controller_binary):
    table = small_reproduction / "runs" / "easy" / "evite" / "run00.evtab"  # learned by the reproduction's run
    readings = load_archive(small_reproduction / "phase1" / "easy" / "archive.npz").sensors.reshape(-1, 8)
    text = "".join(" ".join(f"{v:.9g}" for v in row) + "\n" for row in readings)
    build = tmp_path / "build"
    _run(["cmake", "-S", EXAMPLE, "-B", build, f"-Devite_DIR={cmake_dir}", "-DCMAKE_BUILD_TYPE=Release"])
    _run(["cmake", "--build", build])
    got = _run([build / "act", "--table", table, "--seed", 7], input=text).stdout
    want = _run([controller_binary, "loop", "--table", table, "--seed", 7], input=text).stdout
    assert len(got.splitlines()) == len(readings) >= 400 and len(set(got.splitlines())) > 10
    assert got == want


def test_the_same_targets_build_the_robots_side_for_the_cortex_m4(tmp_path, cmake_dir):
    if shutil.which("arm-none-eabi-g++") is None:
        if os.environ.get("EVITE_REQUIRE_CROSS"):
            pytest.fail("arm-none-eabi-g++ is missing (make embedded-deps installs it)")
        pytest.skip("no arm-none-eabi-g++ (make embedded-deps installs it)")
    build = tmp_path / "arm"
    _run(["cmake", "-S", EXAMPLE, "-B", build, f"-Devite_DIR={cmake_dir}", "-DCMAKE_BUILD_TYPE=Release",
          f"-DCMAKE_TOOLCHAIN_FILE={ROOT / 'cpp' / 'embedded' / 'arm-none-eabi.cmake'}"])
    r = _run(["cmake", "--build", build, "--verbose"])
    # evite::controller_strict's usage requirements reached the cross compiler
    for flag in ("-fno-exceptions", "-fno-rtti", "-DEIGEN_NO_MALLOC", "-ffp-contract=off", "-mcpu=cortex-m4"):
        assert flag in r.stdout
    symbols = _run(["arm-none-eabi-nm", build / "libfirmware_core.a"]).stdout.split("\n")
    defined = {line.split()[-1] for line in symbols if " T " in line}
    undefined = {line.split()[-1] for line in symbols if line.strip().startswith("U ")}
    assert {"evite_firmware_load", "evite_firmware_step"} <= defined
    assert not undefined & {"malloc", "free", "realloc", "calloc", "_Znwj", "_Znaj", "__cxa_throw",
                            "__cxa_allocate_exception"}
