# Mutation testing of the code that computes the reported numbers (docs/testing.md). Included by the Makefile.
#
#   make mutate          both sets below; build/mutate/python.md and cpp.md give the scores and the survivors
#   make mutate-python   cosmic-ray's mutants of the Python modules listed in tests/mutation/python_mutants.py,
#                        against the fast suite (MUTATE_ARGS=--again tries only the last run's survivors again,
#                        --resume runs what the last run had not, --no-run writes the report of what it had)
#   make mutate-cpp      the fixed set of C++ operator mutants of tests/mutation/cpp_mutants.py, against ctest
#                        (MUTATE_ARGS=--resume keeps the verdicts of mutants whose file has not changed, --again
#                        runs their survivors again)
#   make record-mutate   the two reports recorded under docs/results/, then the docs rebuilt
#
# Not part of make test: docs/testing.md says how long it takes.

MUTATE_VENV := build/mutate/venv
# cosmic-ray in a virtual environment of its own: it writes the mutants, the project's .venv runs the tests
COSMIC_RAY  := cosmic-ray==8.7.0
MUTATE_ARGS ?=

.PHONY: mutate mutate-python mutate-cpp record-mutate

mutate: mutate-python mutate-cpp

$(MUTATE_VENV)/.stamp: mk/mutate.mk
	$(PYTHON) -m venv $(MUTATE_VENV)
	$(MUTATE_VENV)/bin/pip install -q "$(COSMIC_RAY)"
	@touch $@

mutate-python: venv $(MUTATE_VENV)/.stamp
	$(MUTATE_VENV)/bin/python tests/mutation/python_mutants.py $(MUTATE_ARGS)

mutate-cpp: .stamp-deps
	$(VPY) tests/mutation/cpp_mutants.py $(MUTATE_ARGS)

record-mutate:
	cp build/mutate/python.md docs/results/mutate-python.md
	cp build/mutate/cpp.md docs/results/mutate-cpp.md
	$(VPY) mk/docs.py
