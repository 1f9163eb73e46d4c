# Every target creates .venv and installs conro with its dev extras (physics, plots, ray and the
# test tools) on first use.  The install compiles the controller core's hot modules and the
# simulator's loop with Cython when it can (setup.py; `conro --version` says which build
# is in use); CONRO_PURE=1 in the environment keeps it pure Python.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
# MicroPython 1.27 (WebAssembly) for the test that runs the controller core on it.
MPY_PKG := @micropython/micropython-webassembly-pyscript@1.27.0
MPY     := .mpy/node_modules/@micropython/micropython-webassembly-pyscript/micropython.mjs
# The compiled build's sources: its extension modules are rebuilt in place (only what
# changed) when one of them is newer, so that the tests never import a stale one.
EXT_SRC := setup.py $(wildcard src/conro/core/*.py src/conro/core/*.pxd src/conro/sim/*.py src/conro/sim/*.pxd src/conro/sim/*.pyx)
EXT     := $(VENV)/.compiled
# `make test-pure`: the same suite on a second install, built without the compiler step.
PURE    := .venv-pure
PURE_STAMP := $(PURE)/.installed

.PHONY: demo test test-pure lint bench mutation mutation-sample storms clean

$(STAMP): pyproject.toml
	@echo "installing conro with MuJoCo, matplotlib, Ray and the test tools into $(VENV) (a minute or two)"
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

$(EXT): $(STAMP) $(EXT_SRC)
	$(BIN)/python setup.py --quiet build_ext --inplace
	touch $(EXT)

# A plain (not editable) install: an editable one would import the compiled modules that
# `make test` builds in src/.  Reinstalled when the sources change.
$(PURE_STAMP): pyproject.toml setup.py $(shell find src/conro -type f -not -name '*.so' -not -path '*/__pycache__/*')
	@echo "installing conro pure Python (CONRO_PURE=1) with its test tools into $(PURE)"
	test -x $(PURE)/bin/python || $(PY) -m venv $(PURE)
	$(PURE)/bin/pip install --quiet --upgrade pip
	rm -rf build/lib*  # a compiled wheel's build, whose extension modules it would pack
	CONRO_PURE=1 $(PURE)/bin/pip install --quiet '.[dev]'
	touch $(PURE_STAMP)

$(MPY):
	npm install --silent --no-audit --no-fund --prefix .mpy $(MPY_PKG)

demo: $(STAMP) $(EXT)
	$(BIN)/conro demo

test: $(STAMP) $(EXT) $(MPY)
	$(BIN)/python -m pytest

# The whole suite on the pure-Python build (CI runs both; tests/test_compiled_build.py
# compares the two builds' bytes).
test-pure: $(PURE_STAMP) $(MPY)
	CONRO_PURE=1 $(PURE)/bin/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check setup.py src tests bench docs
	$(BIN)/ruff format --check setup.py src tests bench docs
	$(BIN)/mypy  # the package, as [tool.mypy] in pyproject.toml sets it

bench: $(STAMP)
	$(BIN)/python bench/probing.py
	$(BIN)/python bench/negotiation.py
	$(BIN)/python bench/recovery.py
	$(BIN)/python bench/physics.py

# Mutation testing of the controller core (long: not part of CI); docs/reliability.md.
# mutmut mutates the .py files and copies src/ as it is: the compiled modules are taken
# out of src/ for the run (they would be imported instead of the mutants) and rebuilt
# after it.
mutation: $(STAMP)
	rm -rf mutants
	find src -name '*.so' -delete; rm -f $(EXT)
	$(BIN)/mutmut run; s=$$?; $(MAKE) $(EXT); exit $$s
	$(BIN)/python bench/mutation_recheck.py
	$(BIN)/python bench/mutation_score.py

# The same on a seeded random sample of 1,000 mutants (about an hour on two cores, and a
# quarter of an hour more to try again the mutants mutmut stopped for time).
mutation-sample: $(STAMP)
	rm -rf mutants
	find src -name '*.so' -delete; rm -f $(EXT)
	$(BIN)/python bench/mutation_sample.py --size 1000 --seed 2026; s=$$?; $(MAKE) $(EXT); exit $$s

# The fault campaign of docs/reliability.md (10,000 storms on every core).
storms: $(STAMP)
	$(BIN)/python bench/storms.py --storms 10000

clean:
	rm -rf $(VENV) $(PURE) .mpy conro-demo .pytest_cache .mypy_cache mutants storm-failures build
	find src -name '*.so' -delete
