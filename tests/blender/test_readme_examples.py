# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Every ```python block of README.md and docs/*.md runs as written, so the examples stay true.

Each block runs in this process (``bpy`` imported, the add-on installed and enabled by
the harness) from the empty scene of the autouse fixture, in a throwaway working
directory. Pure-core lines import ``addon.geometry`` from the source tree (on
``sys.path`` through pytest's ``pythonpath``). A block states its results as
``assert``s, so a wrong value fails here too. Blocks that are not meant to run are
fenced as ```text. Tracebacks point at the page's own file and line numbers.
"""

import re

import pytest
from docs_pages import PAGES, fenced_blocks

# Languages a fenced block may declare; anything else (```py, ```python3) would escape
# this test, so it is refused below.
KNOWN_LANGUAGES = {"", "python", "text"}

BLOCKS = [block for page in PAGES for block in fenced_blocks(page)]
PYTHON_BLOCKS = [block for block in BLOCKS if block["language"] == "python"]


def block_id(position: int, block: dict) -> str:
    slug = re.sub(r"[^a-z0-9]+", "-", block["heading"].lower()).strip("-")
    return f"{position}-{block['page'].stem}-{slug}"


def test_the_pages_have_python_examples_and_no_unknown_fences():
    assert len(PAGES) >= 9, "the docs pages were not found"
    assert len(PYTHON_BLOCKS) >= 7, "the script examples were not found"
    unknown = [
        (block["page"].name, block["line"], block["language"])
        for block in BLOCKS
        if block["language"] not in KNOWN_LANGUAGES
    ]
    assert not unknown, f"fences this test does not run or skip knowingly: {unknown}"


@pytest.mark.parametrize(
    "block",
    PYTHON_BLOCKS,
    ids=[block_id(position, block) for position, block in enumerate(PYTHON_BLOCKS)],
)
def test_readme_example_runs(block, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # files an example writes land here
    # Padding keeps the page's line numbers in tracebacks.
    code = compile("\n" * (block["line"] - 1) + block["source"], str(block["page"]), "exec")
    exec(code, {"__name__": "__readme__"})
