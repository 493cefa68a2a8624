# Two commands do all set-up on a fresh machine that has only python3:
#   make demo   creates .venv, installs thermovib and runs the main job on the SSF case
#   make test   creates .venv with the test extra and runs the whole test suite
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: demo test install install-test clean bench

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e ".[sweep]"
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $@

install: $(VENV)/.installed

install-test: $(VENV)/.installed-test

demo: install
	$(BIN)/thermovib report --case ssf --out thermovib-report

test: install-test
	$(BIN)/python -m pytest

bench: install
	$(BIN)/python benchmarks/report.py
	$(BIN)/python benchmarks/sweep.py

clean:
	rm -rf $(VENV) thermovib-report .pytest_cache .hypothesis
