# CG Geometry: one entry point for every task. Each target creates the pinned virtual
# environment (.venv) itself when it is missing or older than requirements.txt.

PYTHON_BASE ?= $(shell command -v python3.11 || command -v python3)
VENV        := .venv
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.installed-requirements
FUZZ_EXAMPLES ?= 500
manifest    = $(shell sed -n 's/^$(1) = "\(.*\)"/\1/p' blender_manifest.toml)
ZIP         := dist/$(call manifest,id)-$(call manifest,version).zip

.PHONY: venv build test lint demo bench fuzz format clean

venv: $(STAMP)

$(STAMP): requirements.txt
	$(PYTHON_BASE) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	touch $(STAMP)

build: $(STAMP)
	$(PY) tools/extension.py build --output-dir dist

lint: $(STAMP)
	$(PY) -m ruff check .

test: build lint
	$(PY) -m pytest

demo: build
	$(PY) demo_scenes/build_demos.py --zip $(ZIP)

bench: $(STAMP)
	@set -e; for script in bench/bench_*.py; do echo "== $$script"; $(PY) $$script; done

fuzz: build
	CG_GEOMETRY_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -m fuzz

format: $(STAMP)
	$(PY) -m ruff format .
	$(PY) -m ruff check --fix .

clean:
	rm -rf dist build .pytest_cache .ruff_cache
