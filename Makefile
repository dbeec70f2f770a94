# Two commands for a newcomer: `make demo` and `make test`. Both set up .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-$(shell sha256sum pyproject.toml | cut -c1-12)

.PHONY: demo test lint bench fuzz report generate clean tune

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	rm -f $(VENV)/.installed-*
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/wallspec check
	$(BIN)/wallspec generate --check
	$(BIN)/wallspec report --out reports

test: $(STAMP) lint
	$(BIN)/wallspec generate --check
	$(BIN)/pytest -n 2 -q

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python tests/bench/run.py

FUZZ_SECONDS ?= 300
fuzz: $(STAMP)
	$(BIN)/python tests/fuzz/run.py --seconds $(FUZZ_SECONDS)

report: $(STAMP)
	$(BIN)/wallspec report --out reports

generate: $(STAMP)
	$(BIN)/wallspec generate

TUNE_TIME ?= 7200
tune: $(STAMP)
	$(BIN)/wallspec tune spec/wall_following.yaml --rooms 100 --holdout-rooms 200 --seed 0 --time $(TUNE_TIME) --out reports/tune $(if $(EXECUTOR),--executor $(EXECUTOR)) $(if $(RESUME),--resume)

clean:
	rm -rf $(VENV) build reports
