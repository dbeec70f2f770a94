# Two commands for a newcomer: `make demo` and `make test`. Both set up .venv themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# rustup's cargo, also before its env file is sourced
export PATH := $(HOME)/.cargo/bin:$(PATH)
STAMP := $(VENV)/.installed-$(shell sha256sum pyproject.toml | cut -c1-12)

.PHONY: demo test test-slow lint bench fuzz report generate clean tune

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' 2>/dev/null || { \
	  echo "make: wallspec needs Python 3.11 (its dependencies are pinned for it); $(PYTHON) is" \
	    "$$($(PYTHON) -c 'import platform; print("Python " + platform.python_version())' 2>/dev/null || echo missing)" \
	    "— install python3.11 and run: make $(or $(MAKECMDGOALS),demo) PYTHON=python3.11" >&2; \
	  exit 2; }
	@scripts/setup-system || echo "make: carrying on without them (see the line above)"
	@echo "make: setting up $(VENV) with the pinned dependencies (the first time takes a few minutes)"
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -qq --upgrade pip
	@# lenient: the install's import hook maps spec/ to wallspec.spec at the real files (tracebacks name
	@# spec/model.py), and also from the repo root; strict mode's link tree loses wallspec.spec there.
	$(BIN)/pip install --progress-bar off -e '.[dev,ros]' --config-settings editable_mode=lenient
	rm -f $(VENV)/.installed-*
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/wallspec check
	$(BIN)/wallspec generate --check
	$(BIN)/wallspec report --out reports
	@echo "demo done: the report is in reports/report.md (a skipped stage is named above, with its fix)"
	@echo "run wallspec as $(BIN)/wallspec, or first: . $(BIN)/activate"

test: $(STAMP) lint
	$(BIN)/wallspec generate --check
	$(BIN)/pytest -n 2 -q -m "not slow"

# The long tests (kill-at-any-moment generate, loader fuzzing, a full failing report, tunes:
# determinism, a Dask cluster, SIGKILL and resume). .ci/run runs them after make test. A marker
# that selects nothing is a failure: pytest exits 5, and make with it.
test-slow: $(STAMP)
	$(BIN)/pytest -n 2 -q -m slow --dist loadgroup

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python scripts/typecheck.py

bench: $(STAMP)
	$(BIN)/python tests/bench/run.py $(ONLY)

FUZZ_SECONDS ?= 300
fuzz: $(STAMP)
	$(BIN)/python tests/fuzz/run.py --seconds $(FUZZ_SECONDS)

report: $(STAMP)
	$(BIN)/wallspec report --strict --out reports

generate: $(STAMP)
	$(BIN)/wallspec generate

TUNE_SPEC ?= spec/tune/paper_distance.yaml
TUNE_TIME ?= 7200
tune: $(STAMP)
	$(BIN)/wallspec tune $(TUNE_SPEC) --rooms 100 --holdout-rooms 200 --seed 0 --time $(TUNE_TIME) --out reports/tune $(if $(EXECUTOR),--executor $(EXECUTOR)) $(if $(RESUME),--resume)

clean:
	rm -rf $(VENV) build reports
