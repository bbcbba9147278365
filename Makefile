# The commands of the README: `make demo`, `make test` and `make docs`.
# Each creates or reuses .venv and installs what it needs, and no more: `make demo` luciole
# alone (its base dependencies), the others their extras on top. Each set has its own stamp,
# so every step is idempotent, and pip runs again only when pyproject.toml changes.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
OUT ?= out
PIP := $(PY) -m pip install --quiet --disable-pip-version-check

# The extras each command adds to the base install (pyproject.toml's optional-dependencies).
EXTRAS_test := dev,viewer,bench,notebook,farm,web,docs
EXTRAS_lint := dev
EXTRAS_docs := docs,notebook
EXTRAS_bench := bench
EXTRAS_dist := dist

BASE := $(VENV)/.luciole-base
extras = $(VENV)/.luciole-extras-$(1)

.PHONY: demo test lint format bench docs package clean

$(BASE): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) -e .
	@touch $@

# One stamp per extra set: `make test` after `make demo` installs the test extras only.
$(VENV)/.luciole-extras-%: pyproject.toml $(BASE)
	$(PIP) -e '.[$(EXTRAS_$*)]'
	@touch $@

# The report's scene, then its exercise 5 (the swept white light): a 4 s MP4 and a poster frame.
demo: $(BASE)
	$(VENV)/bin/luciole demo -o $(OUT)

test: $(call extras,test)
	$(PY) -m pytest -q

lint: $(call extras,lint)
	$(VENV)/bin/ruff check src tests benchmarks examples tools
	$(VENV)/bin/ruff format --check src tests benchmarks examples tools

format: $(call extras,lint)
	$(VENV)/bin/ruff format src tests benchmarks examples tools
	$(VENV)/bin/ruff check --fix src tests benchmarks examples tools

# The documentation site, strict, into build/site (tools/build_docs.py says what it stages).
docs: $(call extras,docs)
	$(PY) tools/build_docs.py

bench: $(call extras,bench)
	$(PY) benchmarks/bench_render.py
	$(PY) benchmarks/bench_export.py

# The wheel and the sdist into dist/, then the wheel alone in a clean venv outside the
# repository running `luciole demo` (tools/check_package.sh; CI runs it).
package: $(call extras,dist)
	PYTHON=$(PY) tools/check_package.sh

clean:
	rm -rf $(VENV) $(OUT) build dist src/*.egg-info
