# Quick start: `make demo` runs the main job, `make test` runs the tests.
# Both create .venv on first use and install everything from PyPI.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# The venv is the ament prefix: share/<pkg>/msg/*.msg of every message type live there.
export AMENT_PREFIX_PATH := $(abspath $(VENV))
export RMW_IMPLEMENTATION := rmw_fastrtps_cpp
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export NUMBA_CACHE_DIR := $(abspath $(VENV))/numba-cache

.PHONY: demo demo-truck test lint bench soak fuzz clean venv

venv: $(STAMP)

$(STAMP): requirements.txt requirements-dev.txt setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt -r requirements-dev.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e .
	@# ros2 run finds the tools in lib/damper_control; a pip user finds them on PATH once the
	@# venv is active (source .venv/bin/activate), or as .venv/bin/<tool>.
	for f in $(VENV)/lib/damper_control/*; do ln -sf ../lib/damper_control/$$(basename $$f) $(VENV)/bin/; done
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m damper_control.cli.demo

demo-truck: $(STAMP)
	$(PY) -m damper_control.cli.demo --model truck

test: $(STAMP)
	$(PY) -m flake8 damper_control sim_plant test bench setup.py
	$(PY) -m pytest -q test

bench: $(STAMP)
	for f in bench/bench_*.py; do [ $$f = bench/bench_soak.py ] || $(PY) $$f || exit 1; done

soak: $(STAMP)
	$(PY) bench/bench_soak.py --minutes 10

fuzz: $(STAMP)
	$(PY) bench/fuzz_controller.py

clean:
	rm -rf build install log runs .pytest_cache
