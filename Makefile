# evite: `make run` runs the main job, `make test` runs every test.
# Both install what they need on a fresh Debian 12 machine first.

PYTHON   ?= python3
VENV     := .venv
VPY      := $(VENV)/bin/python
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
SUDO     := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
SOURCES  := $(shell find cpp python arenas CMakeLists.txt pyproject.toml -type f -not -path '*/__pycache__/*' 2>/dev/null)

.PHONY: run test check deps browser-deps venv cpp-test py-test soak bench clean

run: venv
	$(VENV)/bin/evite reproduce --preset quick --out out/quick --resume

# pytest runs last, so that the run closes on its summary
test: venv cpp-test embedded fuzz pil-check py-test

# the edit-compile-test loop on a built tree: the package rebuilt only when a source changed, the C++ tests
# in parallel, each side's tests but the slow ones (ctest's label and pytest's mark "slow"), stopping at the first
# failure (make test is the full gate)
check: venv
	@[ -f build/cpp-asan/CMakeCache.txt ] || cmake -S . -B build/cpp-asan -DCMAKE_BUILD_TYPE=Debug -DEVITE_SANITIZE=ON \
	  -DEVITE_BUILD_TESTS=ON -DEVITE_BUILD_PYTHON=OFF
	cmake --build build/cpp-asan -j $(JOBS)
	cd build/cpp-asan && ctest -j $(JOBS) -LE slow --output-on-failure
	$(VENV)/bin/pytest -x -q -m "not slow"

# Debian packages, installed only when missing
APT_PKGS := libbox2d-dev libeigen3-dev
deps: .stamp-deps
.stamp-deps:
	@missing=""; \
	for p in $(APT_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	command -v g++ >/dev/null 2>&1 || missing="$$missing g++"; \
	command -v cmake >/dev/null 2>&1 || missing="$$missing cmake"; \
	command -v make >/dev/null 2>&1 || missing="$$missing make"; \
	$(PYTHON) -c 'import ensurepip, venv' >/dev/null 2>&1 || missing="$$missing python3-venv"; \
	$(PYTHON) -c 'import os, sysconfig, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
	  || missing="$$missing python3-dev"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi
	@touch $@

# the headless browser that the replay page's tests drive (tests/python/browser.py), installed when missing;
# checked at every make test, as what makes a skip of those tests impossible there
BROWSER_PKGS := chromium chromium-driver
browser-deps:
	@$(call apt_missing,$(BROWSER_PKGS))

# the virtual environment with the package installed (rebuilt when a source changes)
venv: .stamp-venv
.stamp-venv: .stamp-deps $(SOURCES)
	[ -x $(VPY) ] || $(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12"
	$(VPY) -m pip install -q --no-build-isolation ".[test,dask]"
	@touch $@

# C++ tests under AddressSanitizer and UndefinedBehaviorSanitizer
cpp-test: .stamp-deps
	cmake -S . -B build/cpp-asan -DCMAKE_BUILD_TYPE=Debug -DEVITE_SANITIZE=ON -DEVITE_BUILD_TESTS=ON -DEVITE_BUILD_PYTHON=OFF
	cmake --build build/cpp-asan -j $(JOBS)
	cd build/cpp-asan && ctest --output-on-failure

# EVITE_REQUIRE_BROWSER=1: a missing browser fails the browser tests instead of skipping them
py-test: venv browser-deps
	EVITE_REQUIRE_BROWSER=1 $(VENV)/bin/pytest -q

# the kill soak: a reproduction killed 20 times over every stage, resumed after each (make test kills it 5 times)
soak: venv
	EVITE_SOAK_KILLS=20 $(VENV)/bin/pytest -q -s tests/python/test_experiment_reproduce_soak.py

bench: venv
	$(VENV)/bin/evite bench sim --arenas easy --total-steps 1000000 --robots 1 --json

clean:
	rm -rf build $(VENV) .stamp-* out

# make embedded, make fuzz (after the rules above, so that `make` alone means `make run`)
include mk/embedded.mk
