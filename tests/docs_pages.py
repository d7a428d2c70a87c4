# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The user's pages (README.md and docs/*.md), read the way the documentation tests need.

``PAGES`` is found, not listed, so a new page is checked as soon as it exists.
:func:`fenced_blocks` gives the code blocks (``test_readme_examples.py`` runs the Python
ones); :func:`prose_sections` gives the text around them, heading by heading, for the
checks of what the pages say about operators, demo files and figures.
"""

import pathlib
import re
from typing import NamedTuple

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
HEADING = re.compile(r"#{1,6} ")


def page_name(page: pathlib.Path) -> str:
    return page.relative_to(ROOT).as_posix()


def fenced_blocks(page: pathlib.Path) -> list[dict]:
    """Every fenced block of ``page``: its language, first line number (1-based), source and
    the nearest heading above it (headings inside fences do not count)."""
    blocks, heading, lines = [], "(top)", page.read_text(encoding="utf-8").splitlines()
    index = 0
    while index < len(lines):
        line = lines[index]
        if line.startswith("```"):
            start = index + 1
            end = start
            while end < len(lines) and not lines[end].startswith("```"):
                end += 1
            assert end < len(lines), f"{page_name(page)}:{index + 1}: unclosed code fence"
            source = "\n".join(lines[start:end]) + "\n"
            blocks.append(
                {
                    "page": page,
                    "language": line[3:].strip(),
                    "line": start + 1,
                    "source": source,
                    "heading": heading,
                    "end": end + 1,
                }
            )
            index = end + 1
            continue
        if HEADING.match(line):
            heading = line.lstrip("#").strip()
        index += 1
    return blocks


class Section(NamedTuple):
    """The prose under one heading of a page (fenced blocks blanked out)."""

    page: pathlib.Path
    heading: str
    line: int  # of the heading, 1-based (0: the text before the first heading)
    text: str

    def paragraphs(self) -> list[str]:
        return [part for part in re.split(r"\n\s*\n", self.text) if part.strip()]


def prose_sections(page: pathlib.Path) -> list[Section]:
    """The sections of ``page``, each with its prose: fenced blocks become blank lines, so
    a paragraph never runs on into code."""
    lines = page.read_text(encoding="utf-8").splitlines()
    for block in fenced_blocks(page):
        for index in range(block["line"] - 2, block["end"]):
            lines[index] = ""
    sections, heading, start, body = [], "(top)", 0, []
    for number, line in enumerate(lines, start=1):
        if HEADING.match(line):
            sections.append(Section(page, heading, start, "\n".join(body)))
            heading, start, body = line.lstrip("#").strip(), number, []
        else:
            body.append(line)
    sections.append(Section(page, heading, start, "\n".join(body)))
    return sections
