# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

# CG Geometry: one entry point for every task.
#
# Every supported Blender has a pinned environment, requirements/blender-X.Y.txt (bpy,
# numpy, the test tools, and the Python it runs on). tools/testenv.sh creates it on first
# use, cached outside the tree (~/.cache/cg-geometry, keyed by the file's contents), from
# the Python on this machine or, where that Python is missing, in a Debian root it
# builds with debootstrap. `make test` runs the whole suite on each; pick one with
# `make test BLENDER=4.5`. Linting, `make build`, `make demo` and `.venv` use the oldest.

BLENDERS    := $(sort $(patsubst requirements/blender-%.txt,%,$(wildcard requirements/blender-*.txt)))
BLENDER     ?= $(BLENDERS)
OLDEST      := $(firstword $(BLENDERS))
TESTENV     := tools/testenv.sh
RUN         := $(TESTENV) run $(OLDEST)
PYTEST_ARGS ?=
# Examples per fuzz test (tests marked fuzz): a fixed budget in every `make test` (about
# half a minute per Blender), a large one in `make fuzz`.
TEST_FUZZ_EXAMPLES ?= 200
FUZZ_EXAMPLES ?= 2000
# The Debian root the GUI tests run Blender in, made once per machine (tools/gui/).
GUI_ROOT    ?= /var/cache/cg-geometry/debian-sid
GUI_ENV     := CG_GEOMETRY_GUI_ROOT=$(GUI_ROOT)
ZIP          = $(shell $(RUN) tools/extension.py path --output-dir dist)

.PHONY: venv native build test lint demo demo-update bench fuzz format clean gui gui-root gui-screenshots

# .venv: a link to the oldest Blender's environment, for targeted runs (.venv/bin/python).
venv:
	@python="$$($(TESTENV) path $(OLDEST))" && rm -rf .venv && ln -s "$${python%/bin/python}" .venv
	@echo ".venv -> $$(readlink .venv)"

# The native ray casting library with Zig's C compiler from the pinned environment
# (bit-identical to numpy: no FMA contraction, no fast-math): `native` for this machine
# only, `build` for every platform, then the per-platform wheels and extension zips.
native:
	$(RUN) tools/native_build.py --platform host

build:
	$(RUN) tools/extension.py build --output-dir dist

# ruff check, and ruff format --check: the Python blocks of the Markdown pages included.
lint:
	$(RUN) -m ruff check .
	$(RUN) -m ruff format --check .

# The whole suite on each Blender in $(BLENDER), one after the other; fails if any fails.
# The GUI tests run too when the machine can make their Debian root; otherwise pytest
# skips them and says why (the root's script says so first). They drive Debian's own
# Blender whatever the pass, so only the first pass runs them.
test: build lint
	@tools/gui/debian_root.sh $(GUI_ROOT) || echo "make test: no Debian root with Blender, the GUI tests will be skipped"
	@status=0; gui=; for version in $(BLENDER); do \
	    echo "== make test on $$($(TESTENV) describe $$version)"; \
	    if $(GUI_ENV) CG_GEOMETRY_FUZZ_EXAMPLES=$(TEST_FUZZ_EXAMPLES) $(TESTENV) run $$version -m pytest $(PYTEST_ARGS) $$gui; then passed="$$passed $$version"; \
	    else status=1; failed="$$failed $$version"; fi; \
	    gui=--ignore=tests/gui; \
	done; \
	echo "== make test: passed on Blender:$${passed:- none}$${failed:+; FAILED on Blender:$$failed}"; \
	exit $$status

gui-root:
	tools/gui/debian_root.sh $(GUI_ROOT)

gui: build gui-root
	$(GUI_ENV) $(RUN) -m pytest -m gui tests/gui

# The sidebar's screenshots in docs/images/gui (each panel, the tab in Czech).
gui-screenshots: build gui-root
	$(GUI_ENV) CG_GEOMETRY_GUI_SCREENSHOTS=docs/images/gui $(RUN) -m pytest tests/gui/test_panels_gui.py

# Demo files are built with the oldest supported Blender, so every newer one reads them.
# `demo` writes them to build/demo/ (outside the tracked tree: a .blend file records
# memory addresses, so every save differs); `demo-update` rewrites the committed copies
# in demo_scenes/ and docs/images/, for a change to a demo.
demo: build
	$(RUN) demo_scenes/build_demos.py --zip $(ZIP)

demo-update: build
	$(RUN) demo_scenes/build_demos.py --zip $(ZIP) --committed

bench:
	@set -e; for version in $(BLENDER); do \
	    echo "== make bench on $$($(TESTENV) describe $$version)"; \
	    for script in bench/bench_*.py; do echo "== $$script"; $(TESTENV) run $$version $$script; done; \
	done

fuzz: build
	@status=0; for version in $(BLENDER); do \
	    echo "== make fuzz on Blender $$version"; \
	    CG_GEOMETRY_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(TESTENV) run $$version -m pytest -m fuzz || status=1; \
	done; exit $$status

format:
	$(RUN) -m ruff format .
	$(RUN) -m ruff check --fix .

clean:
	rm -rf dist build native/build wheels .pytest_cache .ruff_cache .hypothesis
