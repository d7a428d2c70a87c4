# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""The extension platform's conventions, checked on the repository itself (no Blender).

- The manifest has a tagline well under Blender's 64 characters, a maintainer with a
  contact, a website, a copyright line and the GPL-3.0-or-later license, whose full
  text is the file LICENSE.
- The version is written in one place, the manifest: no other file of the repository
  spells it out, and the zips' names come from it.
- Every source file (``.py``, ``.c``, ``.h``, Makefiles, shell scripts), tracked or
  new, starts with the SPDX license header (``python tools/spdx_headers.py`` adds it).
"""

import pathlib
import re
import subprocess
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[1]
MANIFEST = tomllib.loads((ROOT / "blender_manifest.toml").read_text(encoding="utf-8"))
# Blender's limit for the tagline is 64 characters; keep room for translations' habits.
TAGLINE_LIMIT = 58
TEXT_SUFFIXES = {".py", ".md", ".toml", ".txt", ".cfg", ".ini", ".sh", ".c", ".h", ""}


def tracked_files() -> list[pathlib.Path]:
    listed = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    return [ROOT / name for name in listed.split("\0") if name]


def test_tagline_is_short_and_ends_without_punctuation():
    tagline = MANIFEST["tagline"]
    assert 0 < len(tagline) <= TAGLINE_LIMIT, (len(tagline), tagline)
    assert tagline[-1].isalnum()


def test_maintainer_has_a_contact_and_there_is_a_website():
    assert re.fullmatch(r"[^<>]+ <[^<>@\s]+@[^<>@\s]+>", MANIFEST["maintainer"])
    assert re.fullmatch(r"https://\S+", MANIFEST["website"])


def test_copyright_and_license():
    assert MANIFEST["license"] == ["SPDX:GPL-3.0-or-later"]
    assert MANIFEST["copyright"]
    for line in MANIFEST["copyright"]:
        year, _, name = line.partition(" ")
        assert re.fullmatch(r"\d{4}(-\d{4})?", year) and name.strip(), line
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.lstrip().startswith("GNU GENERAL PUBLIC LICENSE")
    assert "Version 3, 29 June 2007" in text
    assert "END OF TERMS AND CONDITIONS" in text
    assert "How to Apply These Terms to Your New Programs" in text


def test_the_version_is_written_only_in_the_manifest():
    version = MANIFEST["version"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", version)
    pattern = re.compile(rf"(?<![\d.]){re.escape(version)}(?![\d.])")
    spelled = [
        path.relative_to(ROOT).as_posix()
        for path in tracked_files()
        if path.suffix in TEXT_SUFFIXES
        and path.name not in ("blender_manifest.toml", "LICENSE")
        and path.parent.name != "requirements"
        and path.is_file()
        and pattern.search(path.read_text(encoding="utf-8", errors="replace"))
    ]
    assert not spelled, f"the version {version} is also written in {spelled}"


def test_the_zip_is_named_from_the_manifest():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import extension
    finally:
        sys.path.remove(str(ROOT / "tools"))
    stem = f"{MANIFEST['id']}-{MANIFEST['version']}"
    assert extension.zip_name("windows-arm64") == f"{stem}-windows_arm64.zip"
    # RUN is this interpreter: inside a Debian root (tools/testenv.sh) the Makefile's own
    # environment of the oldest Blender cannot be made, and the recipe is what is checked.
    make = subprocess.run(
        ["make", "-s", "-n", "demo", f"RUN={sys.executable}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    this_platform = extension.native_build.this_platform().replace("-", "_")
    assert f"dist/{stem}-{this_platform}.zip" in make


def test_every_source_file_has_the_spdx_header():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import spdx_headers
    finally:
        sys.path.remove(str(ROOT / "tools"))
    files = spdx_headers.source_files()
    assert len(files) > 100 and any(path.suffix == ".c" for path in files)
    missing = [
        path.relative_to(ROOT).as_posix() for path in files if not spdx_headers.has_header(path)
    ]
    assert not missing, (
        "source files without the SPDX header (run python tools/spdx_headers.py): "
        + ", ".join(missing)
    )


def test_the_header_tool_adds_what_is_missing_and_keeps_shebangs(tmp_path):
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import spdx_headers
    finally:
        sys.path.remove(str(ROOT / "tools"))
    copyright_text = "SPDX-FileCopyrightText: 2026 Someone"
    script = tmp_path / "run"
    script.write_text("#!/usr/bin/env bash\nset -e\n", encoding="utf-8")
    module = tmp_path / "module.py"
    module.write_text('"""Docstring."""\n', encoding="utf-8")
    licensed = tmp_path / "kernel.c"
    licensed.write_text(f"/* {spdx_headers.LICENSE_TAG}\n *\n * kernel.c\n */\n", encoding="utf-8")
    empty = tmp_path / "empty.py"
    empty.write_text("", encoding="utf-8")
    for path in (script, module, licensed, empty):
        assert spdx_headers.comment_style(path) in ("#", "c")
        assert not spdx_headers.has_header(path)
        assert spdx_headers.add_header(path, copyright_text)
        assert spdx_headers.has_header(path)
        assert not spdx_headers.add_header(path, copyright_text)  # once only
    assert script.read_text(encoding="utf-8").splitlines()[:3] == [
        "#!/usr/bin/env bash",
        f"# {spdx_headers.LICENSE_TAG}",
        f"# {copyright_text}",
    ]
    assert module.read_text(encoding="utf-8").endswith('\n\n"""Docstring."""\n')
    assert licensed.read_text(encoding="utf-8").splitlines()[:3] == [
        f"/* {spdx_headers.LICENSE_TAG}",
        f" * {copyright_text}",
        " *",
    ]
    assert spdx_headers.comment_style(tmp_path / "notes.md") is None
