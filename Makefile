# Every target creates .venv and installs conro with its dev extras (physics, plots, ray and the
# test tools) on first use.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
# MicroPython 1.27 (WebAssembly) for the test that runs the controller core on it.
MPY_PKG := @micropython/micropython-webassembly-pyscript@1.27.0
MPY     := .mpy/node_modules/@micropython/micropython-webassembly-pyscript/micropython.mjs

.PHONY: demo test lint bench mutation mutation-sample storms clean

$(STAMP): pyproject.toml
	@echo "installing conro with MuJoCo, matplotlib, Ray and the test tools into $(VENV) (a minute or two)"
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

$(MPY):
	npm install --silent --no-audit --no-fund --prefix .mpy $(MPY_PKG)

demo: $(STAMP)
	$(BIN)/conro demo

test: $(STAMP) $(MPY)
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check src tests bench docs
	$(BIN)/ruff format --check src tests bench docs
	$(BIN)/mypy  # the package, as [tool.mypy] in pyproject.toml sets it

bench: $(STAMP)
	$(BIN)/python bench/probing.py
	$(BIN)/python bench/negotiation.py
	$(BIN)/python bench/recovery.py
	$(BIN)/python bench/physics.py

# Mutation testing of the controller core (long: not part of CI); docs/reliability.md.
mutation: $(STAMP)
	rm -rf mutants
	$(BIN)/mutmut run
	$(BIN)/python bench/mutation_score.py

# The same on a seeded random sample of 1,000 mutants (about 40 minutes on two cores).
mutation-sample: $(STAMP)
	rm -rf mutants
	$(BIN)/python bench/mutation_sample.py --size 1000 --seed 2026

# The fault campaign of docs/reliability.md (10,000 storms on every core).
storms: $(STAMP)
	$(BIN)/python bench/storms.py --storms 10000

clean:
	rm -rf $(VENV) .mpy conro-demo .pytest_cache .mypy_cache mutants storm-failures
