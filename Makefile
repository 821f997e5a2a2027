# sinktilt: `make run` runs the default study, `make test` the test suite.
# Both set the machine up first (idempotent): YADE from Debian, the venv from pip.
SHELL := /bin/bash
VENV := .venv
PYTHON := $(VENV)/bin/python
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PRESET ?= quick
OUT ?= results/$(PRESET)

.PHONY: setup yade venv run test chaos cluster-test bench clean

setup: yade venv

# YADE runs its own interpreter (/usr/bin/python3 with Debian's numpy and h5py); the CF checker of
# the tests (cfchecks) needs the UDUNITS-2 C library.
yade:
	@if command -v yade >/dev/null && /usr/bin/python3 -c 'import h5py' 2>/dev/null \
	    && /sbin/ldconfig -p | grep -q libudunits2.so.0; then \
	  echo "yade: $$(command -v yade) present"; \
	else \
	  echo "yade: installing from Debian (yade python3-h5py libudunits2-0)"; \
	  $(SUDO) apt-get update -qq && $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq yade python3-h5py libudunits2-0; \
	fi

venv: $(VENV)/.installed

$(VENV)/.installed: pyproject.toml
	python3 -m venv $(VENV)
	$(PYTHON) -m pip install -q --upgrade pip
	$(PYTHON) -m pip install -q -e '.[test]'
	touch $@

run: setup
	$(PYTHON) run.py all --preset $(PRESET) --out $(OUT)

# one worker per core (pytest-xdist): most tests wait on one single-threaded YADE or numpy at a time;
# a file's tests stay in one worker, so that its module fixtures (the real tiny runs) are made once
test: setup
	$(PYTHON) -m pytest -q -n auto --dist loadfile --durations=12 tests

# kill trials: a sweep killed at random and resumed ends as a clean one (tests/chaos.py)
chaos: setup
	$(PYTHON) tests/chaos.py --trials 12 --runs 40

# the Dask executor on a real Slurm (tests/test_slurm_cluster.py): a one-node Slurm on 127.0.0.1
# (cluster/slurm_local.sh, which apt-gets slurm-wlm and munge when absent), the tests, and the
# Slurm stopped again whatever they did
SLURM_STATE ?= /tmp/sinktilt-slurm
cluster-test: setup
	@$(PYTHON) -c 'import dask_jobqueue' 2>/dev/null || $(PYTHON) -m pip install -q -e '.[test,cluster]'
	@export SINKTILT_SLURM_DIR=$(SLURM_STATE) SLURM_CONF=$(SLURM_STATE)/slurm.conf; \
	trap 'cluster/slurm_local.sh down' EXIT; trap 'exit 130' INT TERM; \
	cluster/slurm_local.sh up && $(PYTHON) -m pytest -q -s --durations=5 --slurm tests/test_slurm_cluster.py

bench: setup
	$(PYTHON) bench/run_all.py

clean:
	rm -rf $(VENV) results .pytest_cache
