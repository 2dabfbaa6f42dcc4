# hexgen -- top-level tasks. `make demo` and `make test` are the two set-up commands of the README.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
CONFIG ?= configs/hexapod_paper.toml
DEMO_DIR := build/demo

ROBOTS_DIR = $(shell $(PY) -c "import importlib.metadata as m; print(m.distribution('example-robot-data').locate_file('cmeel.prefix/share/example-robot-data/robots'))" 2>/dev/null)

.PHONY: import-examples walk-a1 trot-a1 firmware-report-a1 demo test venv deps-demo deps-test deps-firmware deps-simulate deps-bench regenerate verify simulate bench firmware-test \
        firmware-report fuzz clean test-steps demo-steps

# System packages: tools/system_deps.py is the one list (installs the missing ones with apt-get on Debian).
# (explicit rules: make skips pattern rules for .PHONY targets)
DEPS_GROUPS := demo test firmware simulate bench
$(addprefix deps-,$(DEPS_GROUPS)):
	@$(PYTHON) tools/system_deps.py $(@:deps-%=%)

$(PY): pyproject.toml constraints.txt
	@echo "hexgen set-up: virtual env $(VENV) with hexgen[test] (pip; once, ~1 min)"
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip setuptools wheel
	$(PY) -m pip install --quiet -c constraints.txt -e '.[test]'
	touch $(PY)

venv: $(PY)

SCENARIO ?= configs/crawl_paper.toml

# The main job on the default robot: generate, build, verify (table), then the paper's 15 s crawl in
# MuJoCo driven by the generated controller, with its summary and plots in build/demo/sim.
demo:
	@start=$$(date +%s); $(MAKE) --no-print-directory demo-steps; rc=$$?; \
	  echo "make demo: $$(( $$(date +%s) - start )) s in all"; exit $$rc

demo-steps: deps-demo $(PY)
	rm -rf $(DEMO_DIR)
	$(VENV)/bin/hexgen generate $(CONFIG) -o $(DEMO_DIR)/generated
	$(VENV)/bin/hexgen build $(DEMO_DIR)/generated -o $(DEMO_DIR)/lib
	$(VENV)/bin/hexgen verify $(CONFIG) --generated $(DEMO_DIR)/generated
	$(VENV)/bin/hexgen simulate $(CONFIG) --scenario $(SCENARIO) --plant mujoco -o $(DEMO_DIR)/sim
	@echo "plots and summary.json of the walk: $(DEMO_DIR)/sim"

# The same walk on both plants, written to build/sim/{mujoco,model} (MuJoCo also renders walk.gif).
# An imported quadruped walking: A1 from example-robot-data's URDF, MuJoCo compiling that same URDF.
walk-a1: import-examples
	$(VENV)/bin/hexgen simulate build/robots/a1.toml --scenario configs/crawl_a1.toml --animate --fps 4 -o build/sim/a1

# The imported A1 trots 20 s at 1 m/s on the generated convex MPC (configs/trot_a1.toml), with its GIF.
trot-a1: import-examples
	$(VENV)/bin/hexgen simulate build/robots/a1.toml --scenario configs/trot_a1.toml --animate --fps 10 -o build/sim/trot_a1

simulate: deps-simulate $(PY)
	$(VENV)/bin/hexgen simulate $(CONFIG) --scenario $(SCENARIO) --plant mujoco --animate --fps 4 -o build/sim/mujoco
	$(VENV)/bin/hexgen simulate $(CONFIG) --scenario $(SCENARIO) --plant model -o build/sim/model

# The full suite, firmware tests included; -rs lists the reason of any skip in the summary. One worker per
# core (pytest-xdist), a test file's tests on one worker so that its module fixtures are built once.
test:
	@start=$$(date +%s); $(MAKE) --no-print-directory test-steps; rc=$$?; \
	  echo "make test: $$(( $$(date +%s) - start )) s in all (set-up included)"; exit $$rc

test-steps: deps-test $(PY)
	$(PY) -m pytest -q -rs -n auto --dist loadfile

# Refresh the checked-in generated/ after changing the default description or the generator.
regenerate: $(PY)
	$(VENV)/bin/hexgen generate configs/hexapod_paper.toml -o generated --robot-regressor

verify: $(PY)
	$(VENV)/bin/hexgen verify $(CONFIG)

# Two real robots from example-robot-data, imported and verified against Pinocchio on the original URDF.
import-examples: deps-test $(PY)
	@mkdir -p build/robots
	$(VENV)/bin/hexgen import "$(ROBOTS_DIR)/a1_description/urdf/a1.urdf" -o build/robots/a1.toml
	$(VENV)/bin/hexgen import "$(ROBOTS_DIR)/solo_description/robots/solo12.urdf" -o build/robots/solo12.toml
	$(VENV)/bin/hexgen verify build/robots/a1.toml -q
	$(VENV)/bin/hexgen verify build/robots/solo12.toml -q

bench: deps-bench $(PY)
	$(PY) -m pip install --quiet -c constraints.txt -e '.[bench]'
	$(PY) benchmarks/generation.py
	$(PY) benchmarks/plot_generation.py
	$(PY) benchmarks/dynamics_bench.py
	$(PY) benchmarks/dynamics_bench.py --config configs/quadruped_4dof.toml
	$(PY) benchmarks/plot_dynamics.py
	$(PY) benchmarks/textbook_rnea.py
	$(PY) benchmarks/fdp_bench.py
	$(PY) benchmarks/fdp_reduction.py
	$(PY) benchmarks/urdf_speed.py
	$(PY) benchmarks/fdp_postcondition_cost.py
	$(PY) benchmarks/control_bench.py
	$(PY) benchmarks/mpc_qp_bench.py

# Cross builds for Cortex-M4F (float), Cortex-M7 (double) and aarch64, run in QEMU, plus ASan/UBSan.
# Their toolchains (gcc-arm-none-eabi, QEMU, ...) are installed by deps-firmware (tools/system_deps.py).
firmware-test: deps-firmware $(PY)
	$(VENV)/bin/hexgen firmware test $(CONFIG)

# firmware-test + flash/RAM/stack/heap/soft-float/instruction figures -> docs/firmware.md, build/firmware/report.json
firmware-report: deps-firmware $(PY)
	$(VENV)/bin/hexgen firmware report $(CONFIG) --doc docs/firmware.md

# The same report for an imported quadruped (A1 from example-robot-data, issue 13): docs/firmware_a1.md
firmware-report-a1: deps-firmware import-examples
	$(VENV)/bin/hexgen firmware report build/robots/a1.toml -o build/firmware-a1 --doc docs/firmware_a1.md

FUZZ_SECONDS ?= 300
fuzz: deps-firmware $(PY)
	$(VENV)/bin/hexgen firmware fuzz $(CONFIG) --seconds $(FUZZ_SECONDS)

clean:
	rm -rf build .pytest_cache
