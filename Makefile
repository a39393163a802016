# Two commands for a newcomer: `make run` and `make test`. Both (re)build .venv when it is
# missing or older than pyproject.toml.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test lint diagrams bench clean fuzz

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/pico-fsm run

# Bytecode is cached under .venv (not beside the sources) even where the environment sets
# PYTHONDONTWRITEBYTECODE: the suite starts ~25 Python processes (xdist workers, CLI runs,
# the wheel's build and venv, a Dask cluster), and each would otherwise compile pico_fsm (and
# the workers the tests' rewritten asserts) anew: ~0.8 s of CPU for a `pico-fsm check`.
test: $(STAMP)
	PYTHONDONTWRITEBYTECODE= PYTHONPYCACHEPREFIX=$(CURDIR)/$(VENV)/pycache \
	  $(BIN)/python -m pytest -n auto --dist loadgroup

lint: $(STAMP)
	$(BIN)/ruff check pico_fsm tests tools
	$(BIN)/mypy
	$(BIN)/lint-imports

diagrams: $(STAMP)
	$(BIN)/python tools/gen_diagrams.py

bench: $(STAMP)
	$(BIN)/python tools/bench_laser.py
	$(BIN)/python tools/bench_perception.py
	$(BIN)/python tools/bench_run.py
	$(BIN)/python tools/bench_batch.py
	$(BIN)/python tools/bench_vision.py

# Issue 14's long fuzz campaign (>= 10 000 mutated inputs, ~30-60 min on 2 cores); counts and
# findings in runs/fuzz/, added up by tools/fuzz_report.py (exit 1 when anything was found).
fuzz: $(STAMP)
	rm -rf runs/fuzz
	PICO_FUZZ=long $(BIN)/python -m pytest tests/test_fuzz_inputs.py -n 2 -p no:cacheprovider
	$(BIN)/python tools/fuzz_report.py runs/fuzz

clean:
	rm -rf $(VENV) runs .pytest_cache .mypy_cache .ruff_cache
