# Two commands for a fresh machine that has only Python 3.11+:
#   make run    set up .venv and run the default workflow on config.yaml
#   make test   set up .venv and run the whole test suite (slow tests included)
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
CORES ?= 2

.PHONY: setup warm browser run test test-fast report sensitivity poincare studies lint format bench mutation clean

setup: $(VENV)/.installed

# The integrator's numba caches, compiled once per clone (and again after an edit of the
# integrator's sources) before the tests, which run the kernels in-process and in scratch
# copies of the project. `make run` does not wait for it: the workflow compiles them in a
# job of its own (dynamics_warm) while the FE jobs run.
dynamics/__pycache__/.warm: $(VENV)/.installed dynamics/integrator.py dynamics/equations.py dynamics/meshtable.py dynamics/dop853_tableau.py
	PYTHONPATH="$(CURDIR)" $(BIN)/python -m pipeline.warm
	touch $@

warm:
	PYTHONPATH="$(CURDIR)" $(BIN)/python -m pipeline.warm

# Reinstall whenever the dependency list changes.
$(VENV)/.installed: pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

run: setup
	$(BIN)/snakemake --cores $(CORES)

report: run
	$(BIN)/snakemake --cores $(CORES) --report results/report.html

# The studies beside the default answer (README, "Studies"): the sensitivity surveys,
# the Poincare maps, or both with results/summary_studies.md.
sensitivity poincare studies: setup
	$(BIN)/snakemake --cores $(CORES) $@

# Two pytest workers (one per core); a test file stays on one worker, so its
# module fixtures (a SLURM cluster) are built once, and the finished tiny workflow
# that several files read is built once for both workers (tests/conftest.py,
# `tiny_workflow`). The files go out in the order tests/conftest.py gives them (the
# longest first), not xdist's default by number of tests; the 25 slowest tests are
# listed at the end. The project's bytecode is written first (pipeline/bytecode.py): the
# tests start hundreds of the stages' processes.
# The kernel compile (CPU) and the browser's install (apt-get, network) run side by side.
test: setup
	$(MAKE) --no-print-directory -j2 browser dynamics/__pycache__/.warm
	$(BIN)/python -m pipeline.bytecode
	$(BIN)/python -m pytest -q -n $(CORES) --dist loadfile --no-loadscope-reorder --durations=25

# The report's browser test (tests/test_report_rules.py) runs Debian's chromium: installed
# here when it is missing and apt-get can run as root (a fresh CI machine); elsewhere the
# test skips and says why.
CHROMIUM ?= /usr/bin/chromium
browser:
	@if [ ! -x "$(CHROMIUM)" ] && command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  echo "installing chromium (apt-get) for the report's browser test"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
	    || echo "chromium could not be installed: the browser test will skip"; \
	fi

test-fast: setup dynamics/__pycache__/.warm
	$(BIN)/python -m pipeline.bytecode
	$(BIN)/python -m pytest -q -m "not slow"

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: setup
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

bench: setup
	for b in benchmarks/*.py; do $(BIN)/python $$b || exit 1; done

# Mutation score of the physics core (cosmic-ray; a benchmark, not part of CI): the
# modules, tests and sample sizes are in mutation/targets.toml; README "Tests and benchmarks".
MUTATION_ARGS ?=
mutation: $(VENV)/.mutation-installed
	nice -n 15 $(BIN)/python mutation/run.py $(MUTATION_ARGS)

$(VENV)/.mutation-installed: $(VENV)/.installed
	$(BIN)/python -m pip install --quiet -e '.[test,mutation]'
	touch $@

clean:
	rm -rf results .snakemake
