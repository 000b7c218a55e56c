# railhunt: the two entry points of the README.
#   make reproduce   set up the environment and run the full reproduction (snakemake)
#   make test        set up the environment and run the tests (CI runs exactly this)
# and for development:
#   make lint        ruff check and snakemake --lint (all but its conda/container lint: README, Tests)
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
CORES  ?= 2
# small dense products only: one BLAS thread per process (see workflow/Snakefile)
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1

.PHONY: setup reproduce test test-fast lint smoke calibrate paper equations clean-results

setup: $(VENV)/.installed

$(VENV)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==26.3"
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]"
	touch $@

reproduce: setup
	$(BIN)/snakemake --cores $(CORES)

smoke: setup
	$(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml config/smoke.yaml

calibrate: setup
	$(BIN)/snakemake --cores 1 calibrate

paper: setup
	$(BIN)/snakemake --cores $(CORES) paper

equations: setup   # docs/equations.md from the symbolic model
	$(BIN)/python -m railhunt.model.equations

test: setup
	$(BIN)/python -m pytest -q

test-fast: setup   # no Snakemake runs and nothing slower than about a second: under a minute with a warm model cache
	$(BIN)/python -m pytest -q -m "not workflow and not slow"

# ruff (pyproject.toml [tool.ruff]), then snakemake --lint. Snakemake's "Specify a conda environment or container
# for each rule" does not apply here (every rule runs in the one virtualenv setup installs from constraints.txt) and
# is the one lint let through: the target fails on any other lint, and on an error (no "Lints for rule" at all).
CONDA_LINT := Specify a conda environment or container for each rule.
lint: setup
	$(BIN)/ruff check .
	@out="$$($(BIN)/snakemake --lint 2>&1)" && { printf '%s\n' "$$out"; exit 0; }; \
	other="$$(printf '%s\n' "$$out" | grep '^    \* ' | grep -vxF '    * $(CONDA_LINT):')"; \
	if [ -z "$$other" ] && printf '%s\n' "$$out" | grep -q '^Lints for rule '; then \
	  echo "snakemake --lint: no lints but the conda/container one," \
	    "for $$(printf '%s\n' "$$out" | grep -cxF '    * $(CONDA_LINT):') rules"; \
	else printf '%s\n' "$$out"; exit 1; fi

clean-results:
	rm -rf results .snakemake
