# Quick start: `make demo` runs the main job, `make test` runs the tests.
# Both create .venv on first use and install everything from PyPI.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# ROS 2 Jazzy CLI and launch sources (not on PyPI), beside the checkout when present.
VENDOR ?= ../shared/vendor/ros2-jazzy
VENDOR_PKGS := rosidl_runtime_py ros2cli ros2pkg ros2run ros2topic ros2node ros2param \
	ros2lifecycle ros2service launch launch_xml launch_yaml launch_ros ros2launch
# The venv is the ament prefix: share/<pkg>/msg/*.msg of every message type live there.
export AMENT_PREFIX_PATH := $(abspath $(VENV))
export RMW_IMPLEMENTATION := rmw_fastrtps_cpp
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export NUMBA_CACHE_DIR := $(abspath $(VENV))/numba-cache

.PHONY: demo demo-truck test test-fast lint bench soak soak-short fuzz clean venv paper \
	docs-check docs-figures docs-tables limit

venv: $(STAMP)

$(STAMP): requirements.txt requirements-dev.txt requirements-plots.txt requirements-ros2cli.txt \
          setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -r requirements.txt -r requirements-dev.txt \
	    -r requirements-plots.txt
	$(PY) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e .
	@# ros2 run finds the tools in lib/damper_control; a pip user finds them on PATH once the
	@# venv is active (source .venv/bin/activate), or as .venv/bin/<tool>.
	for f in $(VENV)/lib/damper_control/*; do ln -sf ../lib/damper_control/$$(basename $$f) $(VENV)/bin/; done
	@# The ament index entry of the editable install: ros2 run / ros2 launch find the package.
	mkdir -p $(VENV)/share/ament_index/resource_index/packages $(VENV)/share/damper_control
	cp resource/damper_control $(VENV)/share/ament_index/resource_index/packages/
	for d in package.xml config; do ln -sfn $(abspath $$d) $(VENV)/share/damper_control/$$d; done
	@# launch files one by one: ros2 launch walks the share folder without following links
	rm -rf $(VENV)/share/damper_control/launch && mkdir -p $(VENV)/share/damper_control/launch
	for f in launch/*.launch.py; do ln -sf $(abspath .)/$$f $(VENV)/share/damper_control/launch/; done
	@# ros2 run / launch / lifecycle / param from the vendored sources, built from a copy
	@# (the shared folder may be read-only).
	if [ -d $(VENDOR) ]; then \
	  $(PY) -m pip install -q --disable-pip-version-check -r requirements-ros2cli.txt && \
	  rm -rf $(VENV)/vendor-src && cp -r $(VENDOR) $(VENV)/vendor-src && chmod -R u+w $(VENV)/vendor-src && \
	  for p in $(VENDOR_PKGS); do \
	    $(PY) -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation \
	      $(VENV)/vendor-src/$$p || exit 1; done && \
	  echo $(abspath test/stubs) > $$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/damper_control_test_stubs.pth; \
	else echo "no $(VENDOR): ros2 run/launch/lifecycle tests will be skipped"; fi
	touch $(STAMP)

# Each run replaces the bags of the one before (runs/demo/, runs/demo_truck/).
demo: $(STAMP)
	$(PY) -m damper_control.cli.demo --overwrite

demo-truck: $(STAMP)
	$(PY) -m damper_control.cli.demo --model truck --overwrite

# flake8 (setup.cfg: style, docstrings, quotes, import order, complexity) and mypy (setup.cfg
# [mypy]: core, bag, optim, ident, can, tools, sim_plant with check_untyped_defs). CI runs it
# through `make test`.
lint: $(STAMP)
	$(PY) -m flake8 damper_control sim_plant test bench setup.py
	$(PY) -m mypy

test: lint
	$(PY) -m pytest -q test

# Executable docs: every command of README.md and docs/ runs (long ones in the short form of
# docs/checks.yaml) in a scratch directory, and the numbers a page shows are compared with
# what the command prints (test/docs_check/test_docs_run.py; ~25 min on 2 quiet cores).
docs-check: $(STAMP)
	DOCS_CHECK=1 $(PY) -m pytest -q -p no:cacheprovider test/docs_check

# The docs' figures and the paper's report, regenerated (never typed): runs/ first, then
# copied into docs/ (make paper ~10 min; the identification loop of docs/damper.md, about a
# minute). The valve sweep's figure comes from the run that
# prints docs/damper.md's tables (bench_reality.py, 20-40 min), so this rewrites those tables
# too: figure and tables of one run. VALVE_SHORT=1: a short form of the figure alone (3
# roads of 20 s, quarter car; a check of the path, its intervals wider), written to
# runs/figures/ only, not copied into docs/.
docs-figures: $(STAMP)
	$(PY) -m damper_control.cli.paper --out runs/paper
	mkdir -p docs/paper/figures docs/figures
	cp runs/paper/report.md docs/paper/report.md
	cp runs/paper/figures/*.png docs/paper/figures/
	mkdir -p runs/figures
	$(PY) bench/bench_identify.py --seeds 10 --duration 50 > runs/figures/identify.txt
	$(PY) bench/bench_identify.py --seeds 10 --duration 50 --kind softening \
	    > runs/figures/identify_softening.txt
	cp runs/figures/identify.txt runs/figures/identify_softening.txt docs/figures/
ifdef VALVE_SHORT
	$(PY) bench/bench_reality.py --models quarter_car --seeds 3 --duration 20 --no-table \
	    --figure runs/figures/valve_sweep_short.png --overwrite
else
	$(PY) docs/make_tables.py $(if $(REUSE),--reuse) docs/damper.md
	cp runs/figures/valve_sweep.png docs/figures/valve_sweep.png
endif

# The docs' generated tables (between `<!-- table from `CMD` ... -->` markers, docs/checks.yaml
# says how), each rewritten from its command's output (runs/docs-tables/ keeps them;
# REUSE=1 takes a kept output of the same command instead of running it again).
docs-tables: $(STAMP)
	$(PY) docs/make_tables.py $(if $(REUSE),--reuse)

# The tests without the slow tier (DDS processes, colcon, launch): a quick check while working.
test-fast: $(STAMP)
	$(PY) -m pytest -q -m 'not slow' test

bench: $(STAMP)
	for f in bench/bench_*.py; do [ $$f = bench/bench_soak.py ] || $(PY) $$f || exit 1; done

# The paper's strategies on both models, 11 roads each: runs/paper/report.md (~10 min).
paper: $(STAMP)
	$(PY) -m damper_control.cli.paper --out runs/paper

# The limit: conflict diagram, causal bound, share of the gap, sequence limit (runs/limit),
# the same on the quarter car's vehicle configuration, on the truck and on the truck's
# vehicle configuration, then the headline.
limit: $(STAMP)
	$(PY) -m damper_control.cli.damper_limit --out runs/limit
	$(PY) -m damper_control.cli.damper_limit --plant-config config/quarter_car_vehicle.yaml \
	    --out runs/limit_vehicle
	$(PY) -m damper_control.cli.damper_limit --model truck --out runs/limit_truck
	$(PY) -m damper_control.cli.damper_limit --model truck --plant-config config/truck_vehicle.yaml \
	    --out runs/limit_truck_vehicle
	$(PY) -m damper_control.cli.damper_limit --headline

# Two runs under load (plain, then the controller's real-time options), sender SCHED_FIFO.
soak: $(STAMP)
	$(PY) bench/bench_soak.py --minutes 10

soak-short: $(STAMP)
	$(PY) bench/bench_soak.py --minutes 2

fuzz: $(STAMP)
	$(PY) bench/fuzz_controller.py

clean:
	rm -rf build install log runs .pytest_cache
