# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""What the pages say about operators and the script API, checked against the installed
add-on's RNA and functions.

Every page (README.md, docs/*.md, found, not listed) is read section by section. An
option a section names must exist on an operator that section names (by id, as
``cg_geometry.fit_line`` or ``fit_line``, or by its label, *Render Analytic
Surfaces*; with none named, an operator of the page), with the default and the enum
items the page gives. The pages name options in these ways, all checked:

- after the word "option" or "options": ``options `segments`, `rings`, `smooth```,
  ``Options: `source` (...), `point`, `tolerance```, ``(option `all_hits` of `cast_ray`
  and `pick_ray`)`` (then only those operators);
- in a bullet list under a line that ends with "options:", each bullet's leading names,
  and the enum items that follow them (``- `plane` is `'XY'`, `'XZ'` or `'YZ'```);
  under "(option `render_pass`):", bullets that start with an item (``- `LAMBERT`
  (default): ...``) are its items;
- ``(default 16)``, ``(default 1 m)``, ``(on by default)`` after an option's name;
- ``domain="POINT"``: the option and its enum item.

The script API's table in docs/scripting.md (and any ``api.name(...)`` on a page) must
give each function's parameters in order, with its defaults, and every function of
``api.__all__`` must be named there.
"""

import ast
import importlib
import inspect
import math
import re
from typing import NamedTuple

import bpy
import pytest
from docs_pages import PAGES, ROOT, Section, page_name, prose_sections

from helpers import ADDON_MODULE

IDENT = r"[a-z_][a-z0-9_]*"
ITEM = r"'?([A-Z][A-Z0-9_]*)'?"
OPTION_WORD = re.compile(r"\b[Oo]ptions?\b:?\s*(?=`)")
DEFAULT = re.compile(rf"`({IDENT})` \((?:default ([^,;)]+)|(on|off) by default)")
ASSIGNED = re.compile(rf"`({IDENT})=(\"[^\"]*\"|'[^']*')`")
BULLET = re.compile(r"^(\s*)[-*] (.*)$")


class Mention(NamedTuple):
    """One thing a page says about an operator option."""

    where: str  # page:line (the section's heading line)
    name: str
    default: str | None = None  # as written: "16", "1 m", "on", "'LAMBERT'"
    item: str | None = None  # an enum item the option must offer
    operators: tuple = ()  # named right there ("of `cast_ray`"); else the section's


def operator_properties() -> dict[str, dict]:
    """Each registered ``cg_geometry`` operator's options: ``{id: {name: bpy prop}}``."""
    operators = {}
    for name in dir(bpy.ops.cg_geometry):
        if name.startswith("_"):
            continue
        rna = getattr(bpy.ops.cg_geometry, name).get_rna_type()
        operators[name] = {p.identifier: p for p in rna.properties if p.identifier != "rna_type"}
    return operators


def operator_labels() -> dict[str, str]:
    return {
        name: getattr(bpy.ops.cg_geometry, name).get_rna_type().name
        for name in dir(bpy.ops.cg_geometry)
        if not name.startswith("_")
    }


def _skip_parentheses(text: str, pos: int) -> int:
    """The position after a balanced ``(...)`` group starting at ``pos`` (else ``pos``)."""
    if pos >= len(text) or text[pos] != "(":
        return pos
    depth = 0
    for index in range(pos, len(text)):
        depth += {"(": 1, ")": -1}.get(text[index], 0)
        if depth == 0:
            return index + 1
    return len(text)


def _chain(text: str, pos: int, token: str) -> tuple[list[str], int]:
    """The backticked ``token``s from ``pos`` on, joined by commas, "and" or "or" (a
    parenthesised remark after each is skipped); and where the chain ends."""
    names, pattern = [], re.compile(rf"\s*`{token}(?:=[^`]*)?`")
    joiner = re.compile(r"\s*(?:,\s*(?:and |or )?|and |or )")
    while match := pattern.match(text, pos):
        names.append(match.group(1))
        pos = _skip_parentheses(text, match.end() + (text[match.end() : match.end() + 1] == " "))
        if not (join := joiner.match(text, pos)):
            break
        pos = join.end()
    return names, pos


def _bullet_lists(text: str):
    """``(intro, bullets)`` for each bullet list right under a line ending with ':' (a
    blank line between is allowed): the intro is that line's paragraph (or bullet) up to
    the colon; the bullets are those at the first bullet's indentation, each with its
    continuation lines."""
    lines = text.splitlines()
    for index, line in enumerate(lines):
        if not line.rstrip().endswith(":"):
            continue
        opening = index
        while opening > 0 and lines[opening - 1].strip() and not BULLET.match(lines[opening]):
            opening -= 1
        intro = " ".join(part.strip() for part in lines[opening : index + 1])
        start = index + 1
        if start < len(lines) and not lines[start].strip():
            start += 1
        first = BULLET.match(lines[start]) if start < len(lines) else None
        if not first:
            continue
        indent, bullets = len(first.group(1)), []
        for follow in lines[start:]:
            bullet = BULLET.match(follow)
            if bullet and len(bullet.group(1)) == indent:
                bullets.append(bullet.group(2))
            elif follow.strip() and (len(follow) - len(follow.lstrip())) > indent and bullets:
                if not (bullet and len(bullet.group(1)) > indent):  # nested lists are not ours
                    bullets[-1] += " " + follow.strip()
            else:
                break
        yield intro, bullets


def mentions(section) -> list[Mention]:
    """Every option mention in ``section`` (a :class:`docs_pages.Section`)."""
    where, text, found = f"{page_name(section.page)}:{section.line}", section.text, []
    for match in OPTION_WORD.finditer(text):
        names, end = _chain(text, match.end(), f"({IDENT})")
        of = re.compile(r"\s*of\s+").match(text, end)
        operators = tuple(_chain(text, of.end(), rf"(?:cg_geometry\.)?({IDENT})")[0]) if of else ()
        found += [Mention(where, name, operators=operators) for name in names]
    for intro, bullets in _bullet_lists(text):
        named = re.search(rf"\(?options? `({IDENT})`\)?:$", intro.strip())
        if named:  # the bullets are the option's enum items
            for bullet in bullets:
                if item := re.match(rf"`{ITEM}`( \(default\))?", bullet):
                    default = f"'{item.group(1)}'" if item.group(2) else None
                    found.append(Mention(where, named.group(1), default, item.group(1)))
            continue
        if not re.search(r"\b[Oo]ptions\b[^.]*:$", intro.strip()):
            continue
        for bullet in bullets:
            names, end = _chain(bullet, 0, f"({IDENT})")
            found += [Mention(where, name) for name in names]
            lead = re.compile(r"\s*(?::|is)\s+(?:one of\s+)?").match(bullet, end)
            if names and lead:
                items, _ = _chain(bullet, lead.end(), ITEM)
                found += [Mention(where, names[-1], item=item) for item in items]
    for match in DEFAULT.finditer(text):
        default = match.group(2) or match.group(3)
        found.append(Mention(where, match.group(1), default.strip()))
    for match in ASSIGNED.finditer(text):
        found.append(Mention(where, match.group(1), item=match.group(2).strip("'\"")))
    return found


def section_operators(section, operators: dict, labels: dict) -> set[str]:
    """The operators ``section`` names: by id in backticks, or by label."""
    ids = set(re.findall(rf"`(?:bpy\.ops\.)?(?:cg_geometry\.)?({IDENT})(?:\(\))?`", section.text))
    named = ids & set(operators)
    named |= {
        name
        for name, label in labels.items()
        if re.search(rf"\b{re.escape(label)}\b", section.text)
    }
    return named


def _default_matches(prop, written: str) -> bool:
    written = written.strip().strip("`")
    if prop.type == "BOOLEAN":
        return {"on": True, "off": False, "True": True, "False": False}.get(written) is prop.default
    if prop.type == "ENUM":
        return written.strip("'\"") == prop.default
    if prop.type in ("INT", "FLOAT"):
        numbers = [float(n) for n in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", written)]
        expected = list(prop.default_array) if getattr(prop, "is_array", False) else [prop.default]
        return len(numbers) == len(expected) and all(
            math.isclose(a, b, rel_tol=1e-6, abs_tol=1e-12)
            for a, b in zip(numbers, expected, strict=True)
        )
    return written.strip("'\"") == prop.default


def problems(mention: Mention, candidates: set[str], operators: dict) -> list[str]:
    having = sorted(name for name in candidates if mention.name in operators[name])
    if not having:
        return [f"{mention.where}: option `{mention.name}` is on none of {sorted(candidates)}"]
    found = []
    for name in having:
        prop = operators[name][mention.name]
        if mention.default is not None and not _default_matches(prop, mention.default):
            shown = list(prop.default_array) if getattr(prop, "is_array", False) else prop.default
            found.append(
                f"{mention.where}: `{name}`'s `{mention.name}` defaults to {shown!r}, "
                f"not {mention.default}"
            )
        if mention.item is not None:
            items = {item.identifier for item in getattr(prop, "enum_items", ())}
            if mention.item not in items:
                found.append(
                    f"{mention.where}: `{name}`'s `{mention.name}` has no item {mention.item}"
                )
    return found


SECTIONS = [section for page in PAGES for section in prose_sections(page)]


@pytest.mark.parametrize("page", PAGES, ids=page_name)
def test_every_option_a_page_names_is_on_its_operator(page):
    operators, labels = operator_properties(), operator_labels()
    sections = [section for section in SECTIONS if section.page == page]
    on_page = set().union(*(section_operators(s, operators, labels) for s in sections))
    found = []
    for section in sections:
        candidates = section_operators(section, operators, labels) or on_page or set(operators)
        for mention in mentions(section):
            named = set(mention.operators) & set(operators)
            found += problems(mention, named or candidates, operators)
    assert not found, "\n".join(found)


def test_the_pages_name_options_in_every_form_the_check_reads():
    """The mentions are found: each form at least once over the pages, and the known
    ones (so a parser that finds nothing cannot pass)."""
    found = [mention for section in SECTIONS for mention in mentions(section)]
    names = {mention.name for mention in found}
    assert {"render_pass", "ao_samples", "ao_distance", "all_hits", "segments"} <= names
    assert {"source", "tolerance", "method", "residual_edges", "pivot", "shape"} <= names
    assert any(m.default == "16" and m.name == "ao_samples" for m in found)
    assert any(m.default == "on" and m.name == "show_results" for m in found)
    assert any(m.item == "LAMBERT" and m.default for m in found)
    assert any(m.item == "POINT" and m.name == "domain" for m in found)
    assert any(m.operators == ("cast_ray", "pick_ray") for m in found)


MISTAKES = {
    "unknown option": ("The AO pass uses `samples` (default 16), *Render Analytic Surfaces*.", 1),
    "wrong default": ("*Render Analytic Surfaces*: `ao_distance` (default 2 m).", 1),
    "wrong item": (
        "`cg_geometry.fit_line` has these options:\n\n- `plane` is `'XY'` or `'XW'`.",
        1,
    ),
    "wrong operator": ("In `fit_line`, (option `all_hits` of `cast_ray`).", 0),
    "option of another": ("In `fit_line`, options `all_hits`, `method`.", 1),
}


@pytest.mark.parametrize("case", sorted(MISTAKES))
def test_the_option_check_catches_its_mistakes(case):
    text, expected = MISTAKES[case]
    section = Section(ROOT / "docs" / "case.md", "case", 1, text)
    operators, labels = operator_properties(), operator_labels()
    candidates = section_operators(section, operators, labels)
    found = []
    for mention in mentions(section):
        named = set(mention.operators) & set(operators)
        found += problems(mention, named or candidates, operators)
    assert len(found) == expected, found


# --- the script API ----------------------------------------------------------------------

SCRIPTING = ROOT / "docs" / "scripting.md"
API_CALL = re.compile(rf"`(?:api\.)?({IDENT})\(([^`]*)\)`")


def api_module():
    return importlib.import_module(f"{ADDON_MODULE}.addon.api")


def api_functions() -> dict:
    api = api_module()
    return {
        name: getattr(api, name) for name in api.__all__ if inspect.isfunction(getattr(api, name))
    }


def _written_parameters(arguments: str) -> list[tuple[str, object]]:
    """``[(name, default or inspect.Parameter.empty)]`` of ``a, b=1, c=(0, 0)``."""
    tree = ast.parse(f"def f({arguments}): pass").body[0].args
    plain = [*tree.posonlyargs, *tree.args]
    defaults = [inspect.Parameter.empty] * (len(plain) - len(tree.defaults)) + [
        ast.literal_eval(node) for node in tree.defaults
    ]
    return [(arg.arg, default) for arg, default in zip(plain, defaults, strict=True)]


def _signature_problems(where: str, function, arguments: str) -> list[str]:
    signature = inspect.signature(function)
    actual = [(p.name, p.default) for p in signature.parameters.values()]
    written = _written_parameters(arguments)
    names_only = all(default is inspect.Parameter.empty for _, default in written)
    if names_only:  # `api.f(context, obj, domain)`: the names, in order
        actual = [(name, inspect.Parameter.empty) for name, _ in actual]
    if written != actual:
        return [f"{where}: {function.__name__}({arguments}), but it is {signature}"]
    return []


def test_the_script_api_signatures_on_the_pages_are_the_functions():
    functions, found, seen = api_functions(), [], set()
    for page in PAGES:
        text = "\n".join(section.text for section in prose_sections(page))
        for match in API_CALL.finditer(text):
            name, arguments = match.groups()
            qualified = match.group(0).startswith("`api.")
            if name in functions and (qualified or page == SCRIPTING) and "..." not in arguments:
                seen.add(name)
                found += _signature_problems(page_name(page), functions[name], arguments)
    assert not found, "\n".join(found)
    scripting = SCRIPTING.read_text(encoding="utf-8")
    unlisted = {name for name in functions if f"`{name}(" not in scripting}
    assert not unlisted, f"docs/scripting.md has no row for {sorted(unlisted)}"
    assert seen >= {"cast_ray", "render_surfaces", "cast_rays_from_mesh"}


def test_the_signature_check_catches_a_missing_parameter():
    cast_ray = api_functions()["cast_ray"]
    assert _signature_problems("case", cast_ray, "context, origin=None")
    assert not _signature_problems(
        "case", cast_ray, ", ".join(inspect.signature(cast_ray).parameters)
    )
