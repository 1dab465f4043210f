# Each target makes .venv (python3 -m venv) and installs the project into it when missing
# or when pyproject.toml has changed: on a fresh machine `make test` is all the set-up.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
INSTALLED := $(VENV)/.installed
EXTRAS := sim,viz,book,dev,dask,site
# pybullet (the extra `bullet`) has wheels for CPython 3.10 and 3.11 on Linux x86-64 only.
# PYBULLET=wheel (the default) installs it where a wheel exists and leaves it out elsewhere,
# where the 3D chapters run on MuJoCo; PYBULLET=build compiles it (a C++ compiler, minutes);
# PYBULLET=no leaves it out. `make pybullet` builds it into an existing .venv.
PYBULLET ?= wheel
BULLET := 'pybullet>=3.2.7'

# `make check`: the fast lane (under 2 minutes): the paper's core, the contracts every world,
# task, model and user keeps, the run keys, the exercises and every docstring's example
CHECK := $(addprefix tests/test_,jacobian kinematics solve stretching avoidance controller \
	params bad_input interfaces tasks_and_loop runs exercises exercise_bank_a exercise_bank_b)

.PHONY: figures figures-paper-scale test check book site lint bench clean pybullet

figures: $(INSTALLED)
	$(PY) -m dimrig figures

figures-paper-scale: $(INSTALLED)
	$(PY) -m dimrig figures --paper-scale

test: $(INSTALLED)
	$(PY) -m pytest

check: $(INSTALLED)
	$(PY) -m pytest $(addsuffix .py,$(CHECK)) dimrig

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
	$(PY) -m pip install --quiet -e '.[$(EXTRAS)]'
	@version=$$($(PY) -c 'import sys, platform; print("Python %d.%d on %s %s" % (sys.version_info[:2] + (platform.system(), platform.machine())))'); \
	case "$(PYBULLET)" in \
	  no) echo "dimrig: pybullet left out (PYBULLET=no): the 3D chapters run on MuJoCo" ;; \
	  build) $(PY) -m pip install --quiet $(BULLET) && \
	    echo "dimrig: pybullet built from source for $$version (PYBULLET=build)" ;; \
	  *) if $(PY) -m pip install --quiet --only-binary=:all: $(BULLET) >/dev/null 2>&1; then \
	      echo "dimrig: pybullet installed from its wheel for $$version: the 3D chapters run on pybullet (DIMRIG_ENGINE=mujoco for MuJoCo)"; \
	    else \
	      echo "dimrig: pybullet has no wheel for $$version, so it is left out and the 3D chapters run on MuJoCo (make pybullet compiles it: a C++ compiler and minutes)"; \
	    fi ;; \
	esac
	touch $@

pybullet: $(INSTALLED)
	$(PY) -m pip install --quiet $(BULLET)
	@echo "dimrig: pybullet installed: the 3D chapters run on it (DIMRIG_ENGINE=mujoco for MuJoCo)"

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis .ruff_cache
