# eots — the two set-up commands are `make reproduce` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DEV    := $(VENV)/.installed-dev
# pip without its bytecode step, which it runs in one process; compileall then writes the
# same .pyc files on every core (docs/numerics.md "The suite's two longest items, later")
PIP    := $(BIN)/pip install --progress-bar on --disable-pip-version-check --no-compile -c constraints.txt
PYC    := $(BIN)/python -m compileall -q -j 0 $(VENV)/lib > /dev/null

.PHONY: venv test reproduce bench lint clean

# eots and what it needs to run (make reproduce, make bench)
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PIP) -e .
	$(PYC)
	touch $(STAMP)

# the same and the test and lint tools ([dev]), in one install
$(DEV): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PIP) -e '.[dev]'
	$(PYC)
	touch $(STAMP) $(DEV)

venv: $(DEV)

test: $(DEV)
	$(BIN)/pytest -q -n 2 --dist loadgroup

reproduce: $(STAMP)
	$(BIN)/eots reproduce --out out --force  # out/ is the Makefile's own folder (make clean deletes it)

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_engine.py
	$(BIN)/python benchmarks/bench_startup.py
	$(BIN)/python benchmarks/bench_baseline.py
	$(BIN)/python benchmarks/bench_azel.py
	$(BIN)/python benchmarks/bench_peers.py
	$(BIN)/python benchmarks/bench_campaign.py
	$(BIN)/python benchmarks/bench_targets.py

lint: $(DEV)
	$(BIN)/ruff check .

clean:
	rm -rf $(VENV) out
