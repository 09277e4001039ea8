# eots — the two set-up commands are `make reproduce` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DEV    := $(VENV)/.installed-dev
# a venv with eots installed editable, extras $(1): pip without its bytecode step, which
# it runs in one process, then compileall writes the same .pyc files on every core
# (docs/numerics.md "The suite's two longest items, later")
install = $(PYTHON) -m venv $(VENV) \
	&& $(BIN)/pip install --progress-bar on --disable-pip-version-check --no-compile \
	   -c constraints.txt -e '.$(1)' \
	&& $(BIN)/python -m compileall -q -j 0 $(VENV)/lib > /dev/null

.PHONY: venv test reproduce bench lint clean

# eots and what it needs to run (make reproduce, make bench)
$(STAMP): pyproject.toml constraints.txt
	$(call install,)
	touch $(STAMP)

# the same and the test and lint tools, in one install
$(DEV): pyproject.toml constraints.txt
	$(call install,[dev])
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
