# Each target makes .venv (python3 -m venv) and installs the project into it when missing
# or when pyproject.toml has changed: on a fresh machine `make test` is all the set-up.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
INSTALLED := $(VENV)/.installed

.PHONY: figures figures-paper-scale test book site lint bench clean

figures: $(INSTALLED)
	$(PY) -m dimrig figures

figures-paper-scale: $(INSTALLED)
	$(PY) -m dimrig figures --paper-scale

test: $(INSTALLED)
	$(PY) -m pytest

book: $(INSTALLED)
	$(VENV)/bin/jupyter lab book/

site: $(INSTALLED)
	$(PY) -m dimrig site site

lint: $(INSTALLED)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

bench: $(INSTALLED)
	$(PY) benchmarks/controller_step.py

$(INSTALLED): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[sim,viz,book,dev,dask,site,mujoco]'
	touch $@

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .ruff_cache
