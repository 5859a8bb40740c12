# One command each: `make study` (set up + default sweep + figures), `make test` (set up + tests).
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
CORES   ?= 2

.PHONY: setup test study bed run clean help

help:
	@echo "make study   set up, run the default sweep (about 15 min on 2 cores), draw the figures"
	@echo "make test    set up and run the test suite (about 5 min)"
	@echo "make setup   only create .venv and install the project"

$(BIN)/saltation: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev,slurm]"
	@touch $@

setup: $(BIN)/saltation

test: setup
	$(BIN)/python -m pytest -q

study: setup
	$(BIN)/snakemake --cores $(CORES) --workflow-profile workflow/profiles/default
	@echo "Figures: results/figures/  Table: results/summary.csv"

clean:
	rm -rf results .snakemake
