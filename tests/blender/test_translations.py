# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The Czech user interface: every user-facing string covered, registered with the add-on.

- Coverage: every string of ours, collected from the installed add-on's registered
  classes through RNA and from the source (``tools/ui_strings.py``), has a Czech entry
  in its translation context, with the same ``str.format`` placeholders; no entry is
  stale; every message that is not a literal is listed below with the reason.
- Registration: the dictionary is in the format ``bpy.app.translations`` reads and is
  registered and unregistered with the add-on.
- Language: with the interface in Czech, labels and messages come out in Czech.

The ``bpy`` module from PyPI is built without international support: there
``bpy.app.translations.register`` does nothing and the interface has no languages, so
the tests that need a real language switch are skipped with that reason; they run in
a regular Blender build.
"""

import importlib
import pathlib
import string
import sys

import addon_utils
import bpy
import pytest

from helpers import ADDON_MODULE

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.append(str(ROOT / "tools"))

from ui_strings import rna_messages, source_messages  # noqa: E402

TRANSLATIONS_MODULE = f"{ADDON_MODULE}.addon.translations"
LOCALE = "cs_CZ"
INTERNATIONAL = bpy.app.build_options.international
NO_INTERNATIONAL = "this Blender (the bpy module) is built without international support"

# Message arguments that are not literals, with why they need no entry of their own and
# the msgids they stand for (those must then have entries).
ALLOWED_UNRESOLVED = {
    ("addon/ops/common.py", "text.format(**values)"): (
        "report() itself: it translates its template before formatting",
        (),
    ),
    ("addon/ops/common.py", "error.translated(pgettext_rpt)"): (
        "a domain error's translated template; the templates are collected where raised",
        (),
    ),
    ("addon/scene/frames.py", "error.translated(pgettext_rpt)"): (
        "a domain error's translated template, reported by the render engine",
        (),
    ),
    ("addon/ops/ray_cast.py", "error.translated(pgettext_tip)"): (
        "a domain error's translated template, shown in the header while picking",
        (),
    ),
    ("addon/ops/common.py", "prop.name"): ("an RNA property name, collected from RNA", ()),
    ("addon/ops/ray_cast.py", "result.surface"): (
        "the kind of surface group hit (SurfaceGroup.kind)",
        ("sphere", "ellipsoid", "quadric", "point"),
    ),
    ("addon/ops/ray_cast.py", "result.roots.kind"): (
        "the line's classification by the discriminant (SphereRoots.kind)",
        ("secant", "tangent", "miss"),
    ),
    ("addon/props/quadric.py", "label"): ("the semi-axis letters", ("A", "B", "C")),
    ("addon/ops/render.py", "PASS_NAMES[result.render_pass]"): (
        "a render pass's enum item name, collected from RNA",
        (),
    ),
    ("addon/ops/mesh_rays.py", "DOMAIN_NAMES[cast.domain]"): (
        "a domain's enum item name, collected from RNA",
        (),
    ),
    ("addon/ops/closest_points.py", "DOMAIN_NAMES[result.domain]"): (
        "a domain's enum item name, collected from RNA",
        (),
    ),
}


@pytest.fixture(scope="module")
def czech():
    """The installed add-on's translation module for Czech."""
    return importlib.import_module(f"{TRANSLATIONS_MODULE}.czech")


@pytest.fixture(scope="module")
def collected(installed_addon):
    """Every ``(context, msgid)`` of ours, with where it comes from; and the unresolved."""
    messages = {key: list(places) for key, places in rna_messages(installed_addon).items()}
    found, unresolved = source_messages(ROOT / "addon")
    for key, places in found.items():
        messages.setdefault(key, []).extend(map(str, places))
    for (path, expression), (_, msgids) in ALLOWED_UNRESOLVED.items():
        for msgid in msgids:
            messages.setdefault(("*", msgid), []).append(f"{path}: {expression}")
    return messages, unresolved


def _fields(text: str) -> list[tuple]:
    """The ``str.format`` replacement fields of ``text``: (name, format spec, conversion)."""
    return sorted(
        (name, spec, conversion)
        for _, name, spec, conversion in string.Formatter().parse(text)
        if name is not None
    )


def test_every_user_facing_string_has_a_czech_entry(collected, czech):
    messages, _ = collected
    entries = czech.translations()
    missing = sorted(
        f"{context!r} {msgid!r}  ({places[0]})"
        for (context, msgid), places in messages.items()
        if (context, msgid) not in entries and msgid not in czech.UNCHANGED
    )
    assert not missing, "untranslated strings:\n" + "\n".join(missing)


def test_no_czech_entry_is_stale(collected, czech):
    messages, _ = collected
    used = {msgid for _, msgid in messages}
    stale = sorted(key for key in czech.translations() if key not in messages)
    assert not stale, "entries for strings the add-on no longer has:\n" + "\n".join(
        map(repr, stale)
    )
    assert not czech.UNCHANGED - used, "UNCHANGED lists strings the add-on does not have"


def test_every_message_argument_is_a_literal_or_explained(collected):
    _, unresolved = collected
    unexplained = sorted(
        f"{item.place}: {item.expression}"
        for item in unresolved
        if (item.place.path, item.expression) not in ALLOWED_UNRESOLVED
    )
    assert not unexplained, (
        "messages that cannot be translated (make them literal templates, or explain them "
        "in ALLOWED_UNRESOLVED):\n" + "\n".join(unexplained)
    )
    present = {(item.place.path, item.expression) for item in unresolved}
    assert not set(ALLOWED_UNRESOLVED) - present, "ALLOWED_UNRESOLVED has stale entries"


def test_placeholders_are_the_same_in_czech(czech):
    different = [
        f"{msgid!r} -> {text!r}"
        for (_, msgid), text in czech.translations().items()
        if _fields(msgid) != _fields(text)
    ]
    assert not different, "placeholders differ:\n" + "\n".join(different)


def test_czech_entries_are_real_translations(czech):
    entries = czech.translations()
    assert all(text.strip() for text in entries.values())
    same = sorted(msgid for (_, msgid), text in entries.items() if msgid == text)
    assert not same, f"entries equal to the English (list them in UNCHANGED): {same}"


def test_feature_groups_agree_on_shared_strings(czech):
    """A string in two groups of the dictionary has one translation (no silent override)."""
    groups = [czech.COMMON, czech.RAY_CASTING, czech.QUADRICS, czech.RENDER]
    groups += [czech.BARYCENTRIC, czech.QUATERNION, czech.LINE_FIT, czech.SHAPE_FIT]
    groups += [czech.QUATERNION_KEYS]
    seen = {}
    for group in groups:
        for msgid, text in group.items():
            assert seen.setdefault(msgid, text) == text, f"{msgid!r} has two translations"


def test_operator_labels_use_the_operator_context(collected, czech):
    messages, _ = collected
    labels = {msgid for (context, msgid) in messages if context == "Operator"}
    assert labels == set(czech.OPERATOR_LABELS)
    for cls in bpy.types.Operator.__subclasses__():
        if cls.__module__.startswith(ADDON_MODULE) and cls.is_registered:
            assert cls.bl_label in labels


def test_dictionary_is_in_the_format_blender_reads():
    translations = importlib.import_module(TRANSLATIONS_MODULE)
    dictionary = translations.translations_dict()
    assert set(dictionary) == {LOCALE}
    for key, text in dictionary[LOCALE].items():
        assert isinstance(key, tuple) and len(key) == 2
        assert all(isinstance(part, str) for part in key) and isinstance(text, str)
    module_names = importlib.import_module(f"{ADDON_MODULE}.addon").MODULE_NAMES
    assert "translations" in module_names


@pytest.mark.skipif(not INTERNATIONAL, reason=NO_INTERNATIONAL)
def test_translations_are_registered_with_the_addon_and_gone_after_disable():
    name = importlib.import_module(TRANSLATIONS_MODULE).__name__
    # While the add-on is enabled its dictionary is registered: a second one is refused.
    with pytest.raises(ValueError):
        bpy.app.translations.register(name, {})
    addon_utils.disable(ADDON_MODULE, default_set=True)
    try:
        bpy.app.translations.register(name, {})  # free again: the add-on unregistered it
        bpy.app.translations.unregister(name)
    finally:
        addon_utils.enable(ADDON_MODULE, default_set=True)
    with pytest.raises(ValueError):
        bpy.app.translations.register(name, {})


@pytest.fixture
def czech_interface():
    """The interface, tooltips and reports in Czech for one test."""
    view = bpy.context.preferences.view
    saved = (view.language, view.use_translate_interface, view.use_translate_tooltips)
    saved_reports = view.use_translate_reports
    view.language = LOCALE
    view.use_translate_interface = view.use_translate_tooltips = True
    view.use_translate_reports = True
    yield
    view.language, view.use_translate_interface, view.use_translate_tooltips = saved
    view.use_translate_reports = saved_reports


@pytest.mark.skipif(not INTERNATIONAL, reason=NO_INTERNATIONAL)
def test_labels_and_messages_in_czech(czech_interface, czech):
    translations = bpy.app.translations
    assert translations.locale.startswith("cs")
    assert translations.pgettext_iface("Fit Line", "Operator") == "Proložit přímku"
    assert translations.pgettext_iface("Cast Ray", "Operator") == "Vrhnout paprsek"
    panel = bpy.types.VIEW3D_PT_cg_line_fit.bl_label
    assert translations.pgettext_iface(panel) == czech.MESSAGES[panel]
    description = bpy.ops.cg_geometry.fit_line.get_rna_type().description
    assert translations.pgettext_tip(description) == czech.MESSAGES[description]
    bpy.ops.object.empty_add()
    with pytest.raises(RuntimeError, match="vyberte alespoň 2 objekty \\(vybráno: 1\\)"):
        bpy.ops.cg_geometry.fit_line()
