"""The e-puck2's capacities n_s x n_a x lambda x mu are written in one file,
cpp/controller/include/evite/controller/epuck2_capacities.hpp; each consumer must hold the values this test reads
from it on its own: the compiled core, evite.target, the screen's pair budget, make's and CMake's firmware
configurations, the default firmware of evite-controller pil, and the firmware built without capacities given."""

import json
import os
import re
import shlex
import shutil
import subprocess

import pytest

from conftest import ROOT
from evite import _core
from evite.experiment import screen
from evite.target import EPUCK2, parse_target

FILE = ROOT / "cpp" / "controller" / "include" / "evite" / "controller" / "epuck2_capacities.hpp"
NAMES = ("EVITE_EPUCK2_MAX_S", "EVITE_EPUCK2_MAX_A", "EVITE_EPUCK2_LAMBDA", "EVITE_EPUCK2_MU")


def _capacities() -> tuple[int, int, int, int]:
    found = dict(re.findall(r"^#define (EVITE_EPUCK2_\w+) (\d+)$", FILE.read_text(), re.M))
    assert sorted(found) == sorted(NAMES), f"{FILE.name} must define exactly {', '.join(NAMES)}, got {found}"
    return tuple(int(found[n]) for n in NAMES)


CAPS = _capacities()
CONFIG = "x".join(map(str, CAPS))


def _make(expression: str) -> str:
    """The value of a make expression in the repository's Makefile (mk/embedded.mk included)."""
    r = subprocess.run(["make", "-s", "--no-print-directory", "-C", str(ROOT),
                        "--eval", f"capacities-test-print: ; @echo '{expression}'", "capacities-test-print"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def test_the_core_and_the_target_hold_the_files_capacities():
    assert tuple(_core.EPUCK2) == CAPS
    for target in (EPUCK2, parse_target("epuck2")):
        assert (target.max_sensor_clusters, target.max_action_clusters, target.max_lam, target.max_mu) == CAPS


def test_the_screens_pair_budget_is_the_files_n_s_times_n_a():
    assert screen.ROBOT_PAIRS == CAPS[0] * CAPS[1]


@pytest.fixture(scope="module")
def pil_commands(tmp_path_factory) -> dict[str, list[str]]:
    """main_pil.cpp's compile command in each pil-* target of cpp/embedded, configured for the Cortex-M4 with no
    configuration given (CMake's defaults; make passes its own)."""
    if shutil.which("arm-none-eabi-g++") is None:
        if os.environ.get("EVITE_REQUIRE_CROSS"):
            pytest.fail("arm-none-eabi-g++ is missing (make embedded-deps installs it)")
        pytest.skip("no arm-none-eabi-g++ (make embedded-deps installs it)")
    build = tmp_path_factory.mktemp("embedded-arm")
    r = subprocess.run(["cmake", "-S", str(ROOT / "cpp" / "embedded"), "-B", str(build),
                        f"-DCMAKE_TOOLCHAIN_FILE={ROOT / 'cpp' / 'embedded' / 'arm-none-eabi.cmake'}",
                        "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    found = {}
    for entry in json.loads((build / "compile_commands.json").read_text()):
        if entry["file"].endswith("/main_pil.cpp"):
            args = shlex.split(entry["command"])
            found[re.search(r"CMakeFiles/([^/]+)\.dir/", args[args.index("-o") + 1]).group(1)] = args
    return found


def test_make_builds_and_runs_the_files_configuration():
    configs = _make("$(PIL_CONFIGS)").split()
    assert configs[0] == CONFIG
    assert _make("$(PIL_QEMU_CONFIG)") == CONFIG


def test_evite_controller_pil_defaults_to_the_files_firmware(controller_binary):
    r = subprocess.run([controller_binary, "pil"], capture_output=True, text=True, timeout=60)
    assert r.returncode != 0
    assert f"build/embedded/pil-qemu-{CONFIG}.elf" in r.stderr


def test_cmake_builds_the_files_configuration_for_the_robot_and_for_qemu(pil_commands):
    # the robot's configurations are make's, the one for QEMU is the file's, each compiled with its capacities
    configs = {name.split("-", 2)[2] for name in pil_commands if name.startswith("pil-epuck2-")}
    assert CONFIG in configs
    assert configs == set(_make("$(PIL_CONFIGS)").split())
    assert [name for name in pil_commands if name.startswith("pil-qemu-")] == [f"pil-qemu-{CONFIG}"]
    for name, args in pil_commands.items():
        given = dict(a[len("-DEVITE_PIL_"):].split("=") for a in args if a.startswith("-DEVITE_PIL_"))
        assert "x".join(given[n] for n in ("MAX_S", "MAX_A", "LAMBDA", "MU")) == name.split("-", 2)[2]


def test_the_firmware_without_capacities_given_is_built_for_the_files(pil_commands):
    # main_pil.cpp through the preprocessor, by the cross compiler with the firmware's flags and include paths, its
    # capacities taken out
    args = pil_commands[f"pil-qemu-{CONFIG}"]
    out = args.index("-o")
    args = [a for a in args[:out] + args[out + 2:] if a != "-c" and not a.startswith("-DEVITE_PIL_")]
    r = subprocess.run([*args, "-E", "-P"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    found = re.search(r"constexpr int kMaxS = (\d+), kMaxA = (\d+), kLambda = (\d+), kMu = (\d+);", r.stdout)
    assert found is not None, "main_pil.cpp no longer declares its capacities as kMaxS, kMaxA, kLambda, kMu"
    assert tuple(int(g) for g in found.groups()) == CAPS
