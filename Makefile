# railhunt: the two entry points of the README.
#   make reproduce   set up the environment and run the full reproduction (snakemake)
#   make test        set up the environment and run the tests (CI runs exactly this)
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
CORES  ?= 2
# small dense products only: one BLAS thread per process (see workflow/Snakefile)
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1

.PHONY: setup reproduce test test-fast smoke calibrate paper equations clean-results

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

clean-results:
	rm -rf results .snakemake
