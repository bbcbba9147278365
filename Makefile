# The commands of the README: `make demo`, `make test` and `make docs`.
# Each creates or reuses .venv and installs what it needs (idempotent: pip runs
# again only when pyproject.toml changes).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.luciole-installed
OUT ?= out

.PHONY: demo test lint format bench docs clean

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check --upgrade pip
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev,viewer,bench,notebook,docs,farm,web]'
	@touch $(STAMP)

# The report's scene, then its exercise 5 (the swept white light): a 4 s MP4 and a poster frame.
demo: $(STAMP)
	@mkdir -p $(OUT)
	$(VENV)/bin/luciole render examples/practical6.toml -o $(OUT)/practical6.png
	$(VENV)/bin/luciole video examples/exercise5.toml -o $(OUT)/exercise5.mp4
	$(VENV)/bin/luciole render examples/exercise5.toml -o $(OUT)/exercise5.png --time 0.5

test: $(STAMP)
	$(PY) -m pytest -q

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks examples tools
	$(VENV)/bin/ruff format --check src tests benchmarks examples tools

format: $(STAMP)
	$(VENV)/bin/ruff format src tests benchmarks examples tools
	$(VENV)/bin/ruff check --fix src tests benchmarks examples tools

# The documentation site, strict, into build/site (tools/build_docs.py says what it stages).
docs: $(STAMP)
	$(PY) tools/build_docs.py

bench: $(STAMP)
	$(PY) benchmarks/bench_render.py
	$(PY) benchmarks/bench_export.py

clean:
	rm -rf $(VENV) $(OUT) build src/*.egg-info
