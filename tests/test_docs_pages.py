# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""What the user's pages say about the repository, checked against it (no Blender).

- Every demo file in ``demo_scenes/`` has its row in ``docs/demos.md``, every picture
  ``make demo`` writes is named there, and every demo file the page names exists.
- No list item is glued onto the end of the previous one (``...nothing).- `cg_...``).
- A measured figure (a time, a size) on a page comes from ``bench/README.md``, where
  the benchmarks record their figures with machine and date, or carries its own date:
  each figure's numbers appear in ``bench/README.md``, or its paragraph gives the day it
  was measured; a figure citing ``bench/README.md`` with a date gives one of its days.
  CONTRIBUTING.md's rough durations (an environment's first build) are the
  developers' and are not checked.

The operator options the pages name are checked in Blender, in
``tests/blender/test_docs_operators.py``.
"""

import re

import pytest
from docs_pages import PAGES, ROOT, page_name, prose_sections

DEMOS_PAGE = ROOT / "docs" / "demos.md"
BENCH = (ROOT / "bench" / "README.md").read_text(encoding="utf-8")
NUMBER = r"\d+(?:[.,]\d+)*"
# A measured figure: a number or a range of numbers, then a unit of time or size.
FIGURE = re.compile(
    rf"(?<![\w.]){NUMBER}(?:\s?[–-]\s?{NUMBER})?\s?(?:ns|µs|ms|s|min|KB|MB|GB)(?![\w/])"
)
DATE = re.compile(r"\b20\d\d-\d\d-\d\d\b")


def test_every_demo_file_has_its_row_in_the_demos_page():
    text = DEMOS_PAGE.read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([\w-]+\.blend)` \|", text, flags=re.MULTILINE))
    files = {path.name for path in (ROOT / "demo_scenes").glob("*.blend")}
    assert files, "no demo files found"
    assert not files - rows, f"demo files without a row in docs/demos.md: {files - rows}"
    named = set(re.findall(r"`([\w-]+\.blend)`", text))
    assert named <= files, f"docs/demos.md names missing demo files: {named - files}"


def test_every_demo_picture_is_named_in_the_demos_page():
    text = DEMOS_PAGE.read_text(encoding="utf-8")
    pictures = {path.stem for path in (ROOT / "docs" / "images").glob("*.png")}
    assert pictures, "no pictures found"
    missing = {stem for stem in pictures if f"`{stem}`" not in text}
    assert not missing, f"pictures docs/demos.md does not describe: {missing}"


# A sentence's end, then a list item's "- " on the same line: a lost line break.
GLUED_ITEM = re.compile(r"[.)]- [`*\w]")


@pytest.mark.parametrize("page", PAGES, ids=page_name)
def test_no_list_item_is_glued_onto_the_previous_one(page):
    glued = [
        line.strip()
        for section in prose_sections(page)
        for line in section.text.splitlines()
        if GLUED_ITEM.search(line)
    ]
    assert not glued, f"{page_name(page)}: a list item lost its line break: {glued}"


def test_the_glued_item_pattern_finds_one_and_not_a_dash():
    assert GLUED_ITEM.search("changes nothing).- `cg_geometry.convert_rotation_mode`")
    assert not GLUED_ITEM.search("the 0–2 diagonal - a split") and not GLUED_ITEM.search("- `a`")


def _in_bench(figure: str) -> bool:
    """Whether every number of ``figure`` appears in bench/README.md as a number."""
    numbers = re.findall(NUMBER, figure)
    return all(re.search(rf"(?<![\d.,]){re.escape(n)}(?![\d]|[.,]\d)", BENCH) for n in numbers)


def _figures(page) -> list[tuple[str, str]]:
    """``(figure, paragraph)`` for every measured figure in the prose of ``page``."""
    return [
        (match.group(), paragraph)
        for section in prose_sections(page)
        for paragraph in section.paragraphs()
        for match in FIGURE.finditer(paragraph)
    ]


@pytest.mark.parametrize("page", PAGES, ids=page_name)
def test_figures_come_from_the_benchmarks_or_carry_their_date(page):
    figures = _figures(page)
    loose = [
        figure
        for figure, paragraph in figures
        if not DATE.search(paragraph) and not _in_bench(figure)
    ]
    assert not loose, (
        f"{page_name(page)}: {loose} are neither in bench/README.md nor dated "
        "(give the figure with the day it was measured, or quote bench/README.md)"
    )
    # A figure that cites the benchmarks gives a day on which they measured.
    cited = {
        day
        for _, paragraph in figures
        if "bench/README.md" in paragraph
        for day in DATE.findall(paragraph)
    }
    unknown = sorted(day for day in cited if day not in BENCH)
    assert not unknown, (
        f"{page_name(page)} cites bench/README.md for {unknown}, a day it has no figures of"
    )


def test_the_figure_check_sees_figures():
    """The pattern finds the figures of the pages (so an empty match cannot pass)."""
    found = [figure for page in PAGES for figure, _ in _figures(page)]
    assert len(found) > 20
    assert FIGURE.fullmatch("0.19–0.22 s") and FIGURE.fullmatch("272–281 KB")
    assert not FIGURE.search("8 spheres") and not FIGURE.search("Blender 4.5")
    assert _in_bench("0.294 s") and not _in_bench("0.2947 s")
